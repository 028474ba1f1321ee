// The line of an input that an error is about, with a caret under the column,
// as compilers show it:
//
//   error: s.toml:10: material.density: must be > 0, got -1
//       density = -1.0
//                 ^
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace demix {

/// Line `line` of `text` (1-based) and a caret under `column` (1-based, in
/// code points, as toml++ counts; a tab counts one), each indented by four
/// spaces and ending in '\n'; "" when the text has no such line. Control
/// characters and bytes that are not UTF-8 show as '?'; a line longer than
/// 100 characters is cut around the column ("...").
std::string source_excerpt(std::string_view text, std::size_t line, std::size_t column);

/// The code-point column of byte column `byte_column` (1-based) of line
/// `line` of `text`.
std::size_t code_point_column(std::string_view text, std::size_t line, std::size_t byte_column);

}  // namespace demix
