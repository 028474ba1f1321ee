// Json::parse: what demix writes reads back the same; bad text is refused
// with the file and line.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "demix/core/error.hpp"
#include "demix/io/json.hpp"

namespace demix {
namespace {

TEST(JsonParse, WhatIsWrittenReadsBackTheSame) {
  Json j = Json::object();
  j["text"] = "quote \" backslash \\ tab \t newline \n bell \x07";
  j["pi"] = 3.141592653589793;
  j["tiny"] = 1e-300;
  j["count"] = std::int64_t(-9007199254740993);  // no double holds it
  j["yes"] = true;
  j["none"] = Json();
  j["list"] = Json::array();
  j["list"].push_back(1.5);
  j["list"].push_back("x");
  j["list"].push_back(Json::object());
  const std::string text = j.dump();
  const Json back = Json::parse(text, "j.json");
  EXPECT_EQ(back.dump(), text);
  EXPECT_EQ(*back.find("text")->as_string(), "quote \" backslash \\ tab \t newline \n bell \x07");
  EXPECT_EQ(*back.find("pi")->as_number(), 3.141592653589793);
  EXPECT_EQ(*back.find("yes")->as_bool(), true);
  EXPECT_EQ(back.find("list")->as_array()->size(), 3u);
  EXPECT_EQ(back.find("missing"), nullptr);
  EXPECT_FALSE(back.find("text")->as_number());
}

TEST(JsonParse, EscapesAndNumbersOfOtherWriters) {
  const Json j = Json::parse(R"({"u": "\u00e9\ud83d\ude00\/", "e": -2.5E+3, "z": 0})", "x");
  EXPECT_EQ(*j.find("u")->as_string(), "\xc3\xa9\xf0\x9f\x98\x80/");
  EXPECT_EQ(*j.find("e")->as_number(), -2500.0);
  EXPECT_EQ(*j.find("z")->as_number(), 0.0);
}

TEST(JsonParse, BadTextIsRefusedWithTheLine) {
  for (const auto& [text, line] : std::initializer_list<std::pair<const char*, int>>{
           {"{\n  \"a\": 1,\n  \"b\": \n}", 4},
           {"[1, 2", 1},
           {"{\"a\" 1}", 1},
           {"\n\ntrue false", 3},
           {"\"open", 1},
           {"01x", 1},
           {"", 1},
           {"{\"a\": tru}", 1}}) {
    try {
      Json::parse(text, "s.json");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("s.json:" + std::to_string(line) + ":"),
                std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace demix
