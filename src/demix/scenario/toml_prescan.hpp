// A guard in front of toml++: Debian's toml++ 3.3.0 reaches undefined
// behaviour (`__builtin_unreachable`) when its whitespace test meets a
// non-ASCII code point of some ranges (U+00A1..U+0499, U+2C6E..U+3067,
// U+FE8C..., ...) where the grammar expects whitespace or syntax: upstream
// marzer/tomlplusplus #190 and #295, fixed after 3.3.0. Found by our
// scenario fuzzer.
//
// toml_prescan refuses, before the text reaches toml++, every place where
// toml++ would test a non-ASCII character that way: outside strings and
// comments (never valid TOML: bare keys are ASCII), after a backslash in a
// basic string (an invalid escape), and after a line-ending backslash in a
// multi-line basic string (valid TOML, but misread). Strings are recognised
// only where the grammar allows one to start, as toml++ does.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace demix {

/// The first place toml++ 3.3.0 cannot read safely, as "line:column: what",
/// or nothing when the text is safe to parse.
std::optional<std::string> toml_prescan(std::string_view text);

}  // namespace demix
