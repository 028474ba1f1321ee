#include "demix/scenario/toml_prescan.hpp"

#include <fmt/format.h>

namespace demix {

std::optional<std::string> toml_prescan(std::string_view text) {
  enum class State { kCode, kComment, kBasic, kLiteral, kMultiBasic, kMultiLiteral };
  State state = State::kCode;
  std::size_t line = 1, line_start = 0;
  const auto at = [&](std::size_t i, std::string_view what) {
    return fmt::format("{}:{}: {}", line, i - line_start + 1, what);
  };
  const auto starts = [&](std::size_t i, std::string_view s) {
    return text.substr(i, s.size()) == s;
  };
  const auto non_ascii = [](char c) { return static_cast<unsigned char>(c) >= 0x80; };
  // A closing """ or ''' may be followed by up to two more quotes that
  // belong to the string.
  const auto close_multi = [&](std::size_t& i, char quote) {
    i += 2;
    for (int extra = 0; extra < 2 && i + 1 < text.size() && text[i + 1] == quote; ++extra)
      ++i;
  };

  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      line_start = i + 1;
    }
    switch (state) {
      case State::kCode:
        if (c == '#') {
          state = State::kComment;
        } else if (starts(i, "\"\"\"")) {
          state = State::kMultiBasic, i += 2;
        } else if (c == '"') {
          state = State::kBasic;
        } else if (starts(i, "'''")) {
          state = State::kMultiLiteral, i += 2;
        } else if (c == '\'') {
          state = State::kLiteral;
        } else if (non_ascii(c)) {
          return at(i, "a non-ASCII character outside a string or a comment");
        }
        break;
      case State::kComment:
        if (c == '\n') state = State::kCode;
        break;
      case State::kBasic:
        if (c == '\\')
          ++i;  // an escaped character (a newline here is invalid TOML anyway)
        else if (c == '"' || c == '\n')
          state = State::kCode;
        break;
      case State::kLiteral:
        if (c == '\'' || c == '\n') state = State::kCode;
        break;
      case State::kMultiBasic:
        if (c == '\\') {
          std::size_t j = i + 1;
          while (j < text.size() && (text[j] == ' ' || text[j] == '\t' || text[j] == '\r'))
            ++j;
          if (j < text.size() && text[j] == '\n') {
            // A line-ending backslash: toml++ tests what follows for
            // whitespace, character by character.
            std::size_t k = j;
            while (k < text.size() &&
                   (text[k] == ' ' || text[k] == '\t' || text[k] == '\r' || text[k] == '\n'))
              ++k;
            if (k < text.size() && non_ascii(text[k]))
              return at(i,
                        "a line-ending backslash followed by a non-ASCII character (toml++ "
                        "3.3.0 misreads it; keep the character on the backslash's line)");
          }
          if (i + 1 < text.size() && text[i + 1] != '\n') ++i;  // the escaped character
        } else if (starts(i, "\"\"\"")) {
          close_multi(i, '"');
          state = State::kCode;
        }
        break;
      case State::kMultiLiteral:
        if (starts(i, "'''")) {
          close_multi(i, '\'');
          state = State::kCode;
        }
        break;
    }
  }
  return std::nullopt;
}

}  // namespace demix
