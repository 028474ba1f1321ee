#include "demix/scenario/source_excerpt.hpp"

#include <algorithm>
#include <vector>

namespace demix {

namespace {

constexpr std::size_t kMaxShown = 100;  // code points of a line shown at most
constexpr std::size_t kBefore = 60;     // of them before the column, when cut

/// Line `line` (1-based) of text without its end of line; false if absent.
bool find_line(std::string_view text, std::size_t line, std::string_view& out) {
  std::size_t start = 0;
  for (std::size_t k = 1; k < line; ++k) {
    const std::size_t nl = text.find('\n', start);
    if (nl == std::string_view::npos) return false;
    start = nl + 1;
  }
  if (start > text.size() || line == 0) return false;
  std::size_t end = text.find('\n', start);
  if (end == std::string_view::npos) end = text.size();
  out = text.substr(start, end - start);
  if (!out.empty() && out.back() == '\r') out.remove_suffix(1);
  return true;
}

/// Length of the UTF-8 sequence at s[i], 0 if it is not one.
std::size_t utf8_length(std::string_view s, std::size_t i) {
  const auto b = static_cast<unsigned char>(s[i]);
  const std::size_t n = b < 0x80           ? 1
                        : (b >> 5) == 0x6  ? 2
                        : (b >> 4) == 0xe  ? 3
                        : (b >> 3) == 0x1e ? 4
                                           : 0;
  if (n == 0 || i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k)
    if ((static_cast<unsigned char>(s[i + k]) >> 6) != 0x2) return 0;
  return n;
}

/// The code points of a line, each as it is shown.
std::vector<std::string> code_points(std::string_view s) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t n = utf8_length(s, i);
    const auto b = static_cast<unsigned char>(s[i]);
    if (n == 0 || (n == 1 && ((b < 0x20 && b != '\t') || b == 0x7f))) {
      out.emplace_back("?");
      ++i;
    } else {
      out.emplace_back(s.substr(i, n));
      i += n;
    }
  }
  return out;
}

}  // namespace

std::string source_excerpt(std::string_view text, std::size_t line, std::size_t column) {
  std::string_view s;
  if (!find_line(text, line, s)) return "";
  const std::vector<std::string> cps = code_points(s);
  const std::size_t col = std::max<std::size_t>(column, 1) - 1;  // 0-based
  std::size_t first = 0, last = cps.size();
  if (cps.size() > kMaxShown) {
    first = col > kBefore ? std::min(col - kBefore, cps.size() - kMaxShown) : 0;
    last = first + kMaxShown;
  }
  std::string shown = first > 0 ? "..." : "", caret = first > 0 ? "   " : "";
  for (std::size_t k = first; k < last; ++k)
    shown += cps[k];
  if (last < cps.size()) shown += "...";
  for (std::size_t k = first; k < col; ++k)
    caret += k < cps.size() && cps[k] == "\t" ? '\t' : ' ';
  return "    " + shown + "\n    " + caret + "^\n";
}

std::size_t code_point_column(std::string_view text, std::size_t line, std::size_t byte_column) {
  std::string_view s;
  if (!find_line(text, line, s)) return byte_column;
  // Stepping as code_points() does: a byte that is not UTF-8 is one column.
  std::size_t col = 1;
  for (std::size_t i = 0; i + 1 < byte_column && i < s.size(); ++col)
    i += std::max<std::size_t>(1, utf8_length(s, i));
  return col;
}

}  // namespace demix
