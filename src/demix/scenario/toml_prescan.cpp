#include "demix/scenario/toml_prescan.hpp"

#include <fmt/format.h>

#include <vector>

namespace demix {

namespace {

/// A small reader of TOML's structure: just enough to know, at each
/// character, whether toml++ reads it as part of a string or a comment (where
/// any character is safe) or as code (where a non-ASCII one is not). Where
/// the text leaves the grammar this reader knows, it stops trusting its
/// structure and treats the rest as code: a refusal there only changes the
/// message of a document toml++ would refuse as well (or one whose non-ASCII
/// text sits in a construct no demix scenario needs).
class Prescan {
 public:
  explicit Prescan(std::string_view text) : t_(text) {}

  std::optional<std::string> run() {
    while (i_ < t_.size()) {
      if (auto p = step()) return p;
    }
    return std::nullopt;
  }

 private:
  enum class Container { kArray, kTable };  // [ ... ] and { ... } values
  enum class Expect {
    kKey,        // a key: at the start of a line, in a table header, after { or , in a table
    kKeyRest,    // after a key part: '.', '=' or (in a header) ']'
    kValue,      // after '=', or '[' or ',' in an array
    kAfterValue  // a newline or comment, ',' or the closing bracket of the container
  };

  bool blank(char c) const { return c == ' ' || c == '\t' || c == '\r'; }
  static bool non_ascii(char c) { return static_cast<unsigned char>(c) >= 0x80; }
  static bool bare_key_char(char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  }
  static bool value_terminator(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == ']' || c == '}' || c == ',' ||
           c == '#';
  }

  std::string at(std::size_t i, std::string_view what) const {
    std::size_t line = 1, start = 0;
    for (std::size_t k = 0; k < i && k < t_.size(); ++k)
      if (t_[k] == '\n') ++line, start = k + 1;
    return fmt::format("{}:{}: {}", line, i - start + 1, what);
  }

  /// One character (or token) of code, or a whole string or comment.
  std::optional<std::string> step() {
    const char c = t_[i_];
    if (non_ascii(c)) return at(i_, "a non-ASCII character outside a string or a comment");
    if (lost_) {  // structure unknown: everything is code
      ++i_;
      return std::nullopt;
    }
    if (blank(c)) {
      ++i_;
      return std::nullopt;
    }
    if (c == '#') {  // a comment, to the end of the line (the newline is handled below)
      while (i_ < t_.size() && t_[i_] != '\n')
        ++i_;
      return std::nullopt;
    }
    const bool in_array = !stack_.empty() && stack_.back() == Container::kArray;
    const bool in_table = !stack_.empty() && stack_.back() == Container::kTable;
    if (c == '\n') {
      ++i_;
      if (stack_.empty() && !header_ && (expect_ == Expect::kAfterValue || expect_ == Expect::kKey))
        expect_ = Expect::kKey;  // the next line starts with a key
      else if (!in_array || (expect_ != Expect::kValue && expect_ != Expect::kAfterValue))
        lost_ = true;  // a newline where TOML allows none
      return std::nullopt;
    }
    if (c == '"' || c == '\'') {
      if (expect_ != Expect::kKey && expect_ != Expect::kValue) return lose();
      if (auto p = string()) return p;
      expect_ = expect_ == Expect::kKey ? Expect::kKeyRest : Expect::kAfterValue;
      return std::nullopt;
    }
    switch (expect_) {
      case Expect::kKey:
        if (c == '[' && stack_.empty() && !header_) {  // a table header, [a] or [[a]]
          header_ = true;
          i_ += t_.substr(i_, 2) == "[[" ? 2 : 1;
          return std::nullopt;
        }
        if (c == '}' && in_table) return close();  // an empty inline table
        if (!bare_key_char(c)) return lose();
        while (i_ < t_.size() && bare_key_char(t_[i_]))
          ++i_;
        expect_ = Expect::kKeyRest;
        return std::nullopt;
      case Expect::kKeyRest:
        if (c == '.') {
          expect_ = Expect::kKey, ++i_;
        } else if (c == '=' && !header_) {
          expect_ = Expect::kValue, ++i_;
        } else if (c == ']' && header_) {
          i_ += t_.substr(i_, 2) == "]]" ? 2 : 1;
          header_ = false;
          expect_ = Expect::kAfterValue;
        } else {
          return lose();
        }
        return std::nullopt;
      case Expect::kValue:
        if (c == '[') {
          stack_.push_back(Container::kArray), ++i_;
        } else if (c == '{') {
          stack_.push_back(Container::kTable), expect_ = Expect::kKey, ++i_;
        } else if (c == ']' && in_array) {
          return close();  // an empty array, or a trailing comma
        } else if (c == ']' || c == '}' || c == ',' || c == '=') {
          return lose();
        } else {
          // A bare value (number, boolean, date): toml++ scans it to a
          // terminator, whatever it holds (quotes, brackets): code.
          while (i_ < t_.size() && !value_terminator(t_[i_])) {
            if (non_ascii(t_[i_]))
              return at(i_, "a non-ASCII character outside a string or a comment");
            ++i_;
          }
          expect_ = Expect::kAfterValue;
        }
        return std::nullopt;
      case Expect::kAfterValue:
        if (c == ',' && (in_array || in_table)) {
          expect_ = in_array ? Expect::kValue : Expect::kKey, ++i_;
          return std::nullopt;
        }
        if ((c == ']' && in_array) || (c == '}' && in_table)) return close();
        return lose();
    }
    return std::nullopt;
  }

  std::optional<std::string> close() {
    stack_.pop_back();
    expect_ = Expect::kAfterValue;
    ++i_;
    return std::nullopt;
  }

  std::optional<std::string> lose() {
    lost_ = true;
    return std::nullopt;
  }

  /// A string starting at i_ (a quote): moves past it. Refuses where toml++
  /// would test a non-ASCII character for whitespace inside it.
  std::optional<std::string> string() {
    const char quote = t_[i_];
    const bool multi = t_.substr(i_, 3) == std::string(3, quote);
    const bool basic = quote == '"';
    i_ += multi ? 3 : 1;
    while (i_ < t_.size()) {
      const char c = t_[i_];
      if (basic && c == '\\') {
        // toml++ tests what follows a backslash for whitespace (a
        // line-ending backslash may have trailing blanks): a non-ASCII
        // character there is an invalid escape it cannot read safely.
        std::size_t j = i_ + 1;
        while (j < t_.size() && blank(t_[j]))
          ++j;
        if (j < t_.size() && non_ascii(t_[j]))
          return at(i_, "a backslash before a non-ASCII character (an invalid escape)");
        if (multi && j < t_.size() && t_[j] == '\n') {
          // A line-ending backslash: so is every character up to the next
          // non-blank one.
          std::size_t k = j;
          while (k < t_.size() && (blank(t_[k]) || t_[k] == '\n'))
            ++k;
          if (k < t_.size() && non_ascii(t_[k]))
            return at(i_,
                      "a line-ending backslash followed by a non-ASCII character (toml++ "
                      "3.3.0 misreads it; keep the character on the backslash's line)");
        }
        i_ += i_ + 1 < t_.size() && t_[i_ + 1] != '\n' ? 2 : 1;
        continue;
      }
      if (multi && t_.substr(i_, 3) == std::string(3, quote)) {
        i_ += 3;
        // Up to two more quotes belong to the string.
        for (int extra = 0; extra < 2 && i_ < t_.size() && t_[i_] == quote; ++extra)
          ++i_;
        return std::nullopt;
      }
      if (!multi && (c == quote || c == '\n')) {
        if (c == '\n') lost_ = true;  // unterminated: toml++ refuses it here
        ++i_;
        return std::nullopt;
      }
      ++i_;
    }
    return std::nullopt;  // unterminated at the end: toml++ refuses it
  }

  std::string_view t_;
  std::size_t i_ = 0;
  std::vector<Container> stack_;
  Expect expect_ = Expect::kKey;
  bool header_ = false;  ///< inside [ ... ] or [[ ... ]]
  bool lost_ = false;    ///< the text left the grammar known here
};

}  // namespace

std::optional<std::string> toml_prescan(std::string_view text) {
  return Prescan(text).run();
}

}  // namespace demix
