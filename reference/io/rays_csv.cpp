#include "rays_csv.hpp"

#include "read_text.hpp"

#include <cstdlib>
#include <sstream>
#include <vector>

namespace polyhit::io {

namespace {
[[noreturn]] void fail(const std::string& file, std::size_t line, const std::string& what) {
  throw Error(file + ":" + std::to_string(line) + ": " + what);
}
std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}
}  // namespace

scenes::RaySet parse_rays_csv(const std::string& text, const std::string& file) {
  std::istringstream in(text);
  std::string raw;
  std::size_t line = 0;
  bool header = false;
  scenes::RaySet rays;
  while (std::getline(in, raw)) {
    ++line;
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    if (trim(raw).empty()) continue;
    std::vector<std::string> fields;
    std::stringstream ls(raw);
    for (std::string f; std::getline(ls, f, ',');) fields.push_back(trim(f));
    if (!raw.empty() && raw.back() == ',') fields.push_back("");
    if (!header) {
      std::string joined;
      for (std::size_t i = 0; i < fields.size(); ++i) joined += (i ? "," : "") + fields[i];
      if (joined != rays_csv_header)
        fail(file, line, "the header must be '" + std::string(rays_csv_header) + "', not '" + joined + "'");
      header = true;
      continue;
    }
    if (fields.size() != 8) fail(file, line, "expected 8 columns, found " + std::to_string(fields.size()));
    float v[8];
    for (int k = 0; k < 8; ++k) {
      char* end = nullptr;
      v[k] = std::strtof(fields[k].c_str(), &end);
      if (fields[k].empty() || *end != '\0')
        fail(file, line, "column " + std::to_string(k + 1) + ": '" + fields[k] + "' is not a number");
    }
    rays.add({v[0], v[1], v[2]}, {v[3], v[4], v[5]}, v[6], v[7]);
  }
  if (!header) fail(file, line, "empty file: the header '" + std::string(rays_csv_header) + "' is missing");
  return rays;
}

scenes::RaySet read_rays_csv(const std::string& path) { return parse_rays_csv(read_text(path), path); }

}  // namespace polyhit::io
