#include "float_csv.hpp"

#include <cstdlib>
#include <sstream>
#include <vector>

#include "polyhit/types.hpp"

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

void parse_float_csv(const std::string& text, const std::string& file, const std::string& header_text, int columns,
                     const std::function<void(const float*, std::size_t)>& row) {
  std::istringstream in(text);
  std::string raw;
  std::size_t line = 0;
  bool header = false;
  std::vector<float> v(static_cast<std::size_t>(columns));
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
      if (joined != header_text) fail(file, line, "the header must be '" + header_text + "', not '" + joined + "'");
      header = true;
      continue;
    }
    if (fields.size() != v.size())
      fail(file, line, "expected " + std::to_string(columns) + " columns, found " + std::to_string(fields.size()));
    for (std::size_t k = 0; k < v.size(); ++k) {
      char* end = nullptr;
      v[k] = std::strtof(fields[k].c_str(), &end);
      if (fields[k].empty() || *end != '\0')
        fail(file, line, "column " + std::to_string(k + 1) + ": '" + fields[k] + "' is not a number");
    }
    row(v.data(), line);
  }
  if (!header) fail(file, line, "empty file: the header '" + header_text + "' is missing");
}

}  // namespace polyhit::io
