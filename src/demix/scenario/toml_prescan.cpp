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

  // The last significant character of code (whitespace and comments
  // skipped). A quote opens a string only where the grammar allows one: at
  // the start of a line or after '=', '[', ',', '{' or '.'. Elsewhere (inside
  // a malformed number, say) toml++ does not read a string either, and what
  // follows is code. (Found by the fuzzer: `n = 1_0ou_'<non-ASCII>`.)
  char last = '\n';
  const auto string_may_start = [&] {
    return last == '\n' || last == '=' || last == '[' || last == ',' || last == '{' || last == '.';
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      line_start = i + 1;
    }
    switch (state) {
      case State::kCode:
        if (non_ascii(c)) return at(i, "a non-ASCII character outside a string or a comment");
        if (c == '#') {
          state = State::kComment;
        } else if ((c == '"' || c == '\'') && string_may_start()) {
          const bool multi = text.substr(i, 3) == std::string(3, c);
          if (c == '"')
            state = multi ? State::kMultiBasic : State::kBasic;
          else
            state = multi ? State::kMultiLiteral : State::kLiteral;
          if (multi) i += 2;
        } else if (c != ' ' && c != '\t' && c != '\r') {
          last = c;
        }
        break;
      case State::kComment:
        if (c == '\n') state = State::kCode, last = '\n';
        break;
      case State::kBasic:
      case State::kMultiBasic: {
        const bool multi = state == State::kMultiBasic;
        if (c == '\\') {
          // toml++ tests what follows a backslash for whitespace (a
          // line-ending backslash may have trailing blanks): a non-ASCII
          // character there is an invalid escape it cannot read safely.
          std::size_t j = i + 1;
          while (j < text.size() && (text[j] == ' ' || text[j] == '\t' || text[j] == '\r'))
            ++j;
          if (j < text.size() && non_ascii(text[j]))
            return at(i, "a backslash before a non-ASCII character (an invalid escape)");
          if (multi && j < text.size() && text[j] == '\n') {
            // A line-ending backslash: so is every character up to the next
            // non-blank one.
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
        } else if (multi && starts(i, "\"\"\"")) {
          close_multi(i, '"');
          state = State::kCode, last = '"';
        } else if (!multi && (c == '"' || c == '\n')) {
          state = State::kCode, last = c;
        }
        break;
      }
      case State::kLiteral:
        if (c == '\'' || c == '\n') state = State::kCode, last = c;
        break;
      case State::kMultiLiteral:
        if (starts(i, "'''")) {
          close_multi(i, '\'');
          state = State::kCode, last = '\'';
        }
        break;
    }
  }
  return std::nullopt;
}

}  // namespace demix
