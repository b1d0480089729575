// reference/io/float_csv.hpp: CSV files of float columns under a fixed header, the shape
// of the rays and points files.
#pragma once

#include <functional>
#include <string>

namespace polyhit::io {

// Calls row(values, line) for each data row, values[0 .. columns) parsed like strtof (decimal,
// hex floats, inf, nan). The first non-blank line must be `header`. Errors throw
// polyhit::Error as "FILE:LINE: what is wrong". Blank lines are skipped.
void parse_float_csv(const std::string& text, const std::string& file, const std::string& header, int columns,
                     const std::function<void(const float*, std::size_t)>& row);

}  // namespace polyhit::io
