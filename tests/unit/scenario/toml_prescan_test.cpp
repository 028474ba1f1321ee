// toml_prescan: non-ASCII text is fine in strings and comments, refused where
// toml++ 3.3.0 would test it for whitespace.
#include "demix/scenario/toml_prescan.hpp"

#include <gtest/gtest.h>

namespace demix {
namespace {

TEST(TomlPrescan, NonAsciiInStringsAndCommentsIsFine) {
  EXPECT_FALSE(toml_prescan("# Džiugys et al.\na = \"é\"\nb = 'ß' # ü\n"));
  EXPECT_FALSE(toml_prescan("s = \"\"\"\nmulti é \"quoted\" \\\" line\n\"\"\"\nt = '''ü'''\n"));
  EXPECT_FALSE(toml_prescan("s = \"\"\"a\"\"\"\"\"\nx = 1\n"));  // closing """ plus two quotes
  EXPECT_FALSE(toml_prescan("s = \"\"\"a \\\n   b\"\"\"\n"));    // line-ending backslash, ASCII
  EXPECT_FALSE(toml_prescan("\"ключ\" = 1\n"));                  // a quoted key
}

TEST(TomlPrescan, NonAsciiOutsideStringsIsRefusedWithItsPlace) {
  EXPECT_EQ(toml_prescan("a = 1\nb = 2 é\n"),
            "2:7: a non-ASCII character outside a string or a comment");
  EXPECT_TRUE(toml_prescan("[sé]\n"));
  EXPECT_TRUE(toml_prescan("a = \"x\" é\n"));    // after a string closed
  EXPECT_TRUE(toml_prescan("a = 'x\né = 1\n"));  // an unterminated literal ends at the line
  // A quote inside a malformed value does not open a string (found by the fuzzer).
  EXPECT_TRUE(toml_prescan("nt = 1_0ou_'\xce\x90\x8a'\n"));
  EXPECT_TRUE(toml_prescan("a = \"x\"'é'\n"));
  EXPECT_FALSE(toml_prescan("a = [ # é\n  'é', \"é\",\n  { b = \"é\" } ]\n\"é\" = 1\n"));
  EXPECT_TRUE(toml_prescan("a = [0.'é']\n"));  // a quote inside a number (the fuzzer)
  EXPECT_FALSE(toml_prescan("c.\"é\" = 1\n[\"é\".x]\n[[y.'é']]\nz = {}\n"));  // quoted keys
  EXPECT_TRUE(toml_prescan("a = 1='é'\n"));   // '=' inside a value: not a string
  EXPECT_TRUE(toml_prescan("a = x{'é'}\n"));  // nor '{'
  EXPECT_TRUE(toml_prescan("a\"é\" = 1\n"));  // a quote glued to a key: structure lost
  // The paper's scenario, with a non-ASCII comment and string.
  EXPECT_FALSE(
      toml_prescan("# Džiugys\n[[body]]\nname = \"bär\"\nrectangles = [\n  { origin = "
                   "[0.05, 0.0, 0.0], u = [0.0, 0.05, 0.0] },   # front\n]\n"));
}

TEST(TomlPrescan, LineEndingBackslashBeforeNonAsciiIsRefused) {
  const auto p = toml_prescan("s = \"\"\"\\\n§\"\"\"\n");  // upstream toml++ issue 190
  ASSERT_TRUE(p);
  EXPECT_EQ(p->substr(0, 4), "1:8:");
  EXPECT_TRUE(toml_prescan("s = \"\"\"a\\  \r\n\n   \xc2\xa7\"\"\"\n"));
  // A backslash before a non-ASCII character, in either kind of basic string.
  EXPECT_TRUE(toml_prescan("s = \"\"\"]\\\xef\xbb\xbe\"\"\"\n"));
  EXPECT_TRUE(toml_prescan("s = \"a\\ \xc3\xa9\"\n"));
  EXPECT_FALSE(toml_prescan("s = \"\\u00e9 \\\\ \xc3\xa9\"\n"));  // escapes, then é
}

}  // namespace
}  // namespace demix
