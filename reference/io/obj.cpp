#include "obj.hpp"

#include "read_text.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace polyhit::io {

namespace {

[[noreturn]] void fail(const std::string& file, std::size_t line, const std::string& what) {
  throw Error(file + ":" + std::to_string(line) + ": " + what);
}

float parse_float(const std::string& tok, const std::string& file, std::size_t line) {
  errno = 0;
  char* end = nullptr;
  const float v = std::strtof(tok.c_str(), &end);
  if (tok.empty() || *end != '\0') fail(file, line, "'" + tok + "' is not a number");
  if (!std::isfinite(v)) fail(file, line, "coordinate '" + tok + "' is not finite");
  return v;
}

}  // namespace

bool Obj::all_triangles() const {
  for (std::size_t f = 0; f < faces(); ++f)
    if (offsets[f + 1] - offsets[f] != 3) return false;
  return true;
}

Obj parse_obj(const std::string& text, const std::string& file) {
  Obj obj;
  std::istringstream in(text);
  std::string raw;
  std::size_t line = 0;
  while (std::getline(in, raw)) {
    ++line;
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    std::istringstream ls(raw);
    std::string kind;
    if (!(ls >> kind)) continue;
    if (kind == "v") {
      std::string x, y, z, extra;
      if (!(ls >> x >> y >> z)) fail(file, line, "a vertex needs 3 coordinates");
      obj.positions.push_back({parse_float(x, file, line), parse_float(y, file, line), parse_float(z, file, line)});
      // an optional w or vertex colour may follow; it is ignored
    } else if (kind == "f") {
      std::string tok;
      std::size_t n = 0;
      while (ls >> tok) {
        const std::string first = tok.substr(0, tok.find('/'));
        errno = 0;
        char* end = nullptr;
        const long idx = std::strtol(first.c_str(), &end, 10);
        if (first.empty() || *end != '\0' || errno == ERANGE) fail(file, line, "'" + tok + "' is not a vertex index");
        const long count = static_cast<long>(obj.positions.size());
        const long resolved = idx > 0 ? idx - 1 : count + idx;
        if (idx == 0 || resolved < 0 || resolved >= count)
          fail(file, line, "vertex index " + first + " is out of range (" + std::to_string(count) + " vertices so far)");
        obj.indices.push_back(static_cast<std::uint32_t>(resolved));
        ++n;
      }
      if (n < 3) fail(file, line, "a face needs at least 3 vertices, this one has " + std::to_string(n));
      obj.offsets.push_back(static_cast<std::uint32_t>(obj.indices.size()));
      obj.face_lines.push_back(line);
    }
  }
  return obj;
}

Obj read_obj(const std::string& path) { return parse_obj(read_text(path), path); }

}  // namespace polyhit::io
