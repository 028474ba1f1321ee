// A guard in front of toml++: Debian's toml++ 3.3.0 reaches undefined
// behaviour (`__builtin_unreachable`) when its whitespace test meets a
// non-ASCII code point in some ranges (U+00A1..U+0499, U+2C6E..U+3067) where
// the grammar expects whitespace or syntax: upstream marzer/tomlplusplus
// #190 and #295, fixed after 3.3.0. Found by our scenario fuzzer.
//
// Outside strings and comments, valid TOML is ASCII; the one valid place the
// parser tests a non-ASCII character for whitespace is the first character
// after a line-ending backslash in a multi-line basic string. toml_prescan
// refuses both before the text reaches toml++, so that no input can.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace demix {

/// The first place toml++ 3.3.0 cannot read safely, as "line:column: what",
/// or nothing when the text is safe to parse.
std::optional<std::string> toml_prescan(std::string_view text);

}  // namespace demix
