// reference/io/read_text.hpp: a whole file as a string.
#pragma once

#include <fstream>
#include <sstream>
#include <string>

#include "polyhit/types.hpp"

namespace polyhit::io {

// Throws polyhit::Error "PATH: cannot open the file".
inline std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(path + ": cannot open the file");
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace polyhit::io
