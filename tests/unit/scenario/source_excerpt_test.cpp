// The line of an error with a caret under its column.
#include "demix/scenario/source_excerpt.hpp"

#include <gtest/gtest.h>

#include <string>

namespace demix {
namespace {

TEST(SourceExcerpt, CaretUnderTheColumn) {
  EXPECT_EQ(source_excerpt("[a]\nx = -1.0\n", 2, 5), "    x = -1.0\n        ^\n");
  EXPECT_EQ(source_excerpt("[a]\r\nx = 1\r\n", 2, 1), "    x = 1\n    ^\n");  // no '\r' shown
  EXPECT_EQ(source_excerpt("[a\n", 1, 3), "    [a\n      ^\n");  // past the end of the line
  EXPECT_EQ(source_excerpt("[a]\n", 3, 1), "");                  // no such line
  EXPECT_EQ(source_excerpt("[a]\n", 0, 1), "");
}

TEST(SourceExcerpt, TabsAndCodePointsKeepTheCaretAligned) {
  // toml++ counts code points: "μ" is one column; a tab is kept in the caret line.
  EXPECT_EQ(source_excerpt("\tx = \"μ\" y\n", 1, 10), "    \tx = \"μ\" y\n    \t        ^\n");
  EXPECT_EQ(code_point_column("x = \"μμ\" y", 1, 12), 10u);  // bytes -> code points
  EXPECT_EQ(code_point_column("ab", 1, 2), 2u);
}

TEST(SourceExcerpt, ControlBytesAndLongLines) {
  EXPECT_EQ(source_excerpt(std::string("a\x01\xff=", 4), 1, 4),
            "    a?"
            "?=\n       ^\n");  // (no trigraph)
  const std::string line = std::string(150, 'a') + "!" + std::string(150, 'b');
  const std::string shown = source_excerpt(line, 1, 151);
  const std::string first = shown.substr(0, shown.find('\n'));
  EXPECT_EQ(first.size(), 4 + 3 + 100 + 3u);  // indent, "...", 100 characters, "..."
  EXPECT_EQ(first.substr(0, 7), "    ...");
  // The caret stands under the '!'.
  const std::string caret = shown.substr(shown.find('\n') + 1);
  EXPECT_EQ(first[caret.find('^')], '!');
}

}  // namespace
}  // namespace demix
