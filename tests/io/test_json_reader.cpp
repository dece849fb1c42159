// io::parse_json and io::JsonNode: every error names the file and where (line and column, or
// the JSON pointer) and what was expected; nesting past kMaxJsonDepth is refused, not recursed.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "silosense/io/errors.h"
#include "silosense/io/json_reader.h"

namespace silosense::io {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(JsonReader, SyntaxErrorNamesFileLineColumnAndByte) {
  const std::string e = error_of([] { parse_json("{\"a\": 1,\n \"b\": tru}", "f.json"); });
  EXPECT_THAT(e, HasSubstr("f.json: not valid JSON: parse error at line 2, column "));
  EXPECT_THAT(e, HasSubstr("(byte "));
  EXPECT_THAT(e, Not(HasSubstr("[json.exception")));
}

TEST(JsonReader, DepthIsLimitedWhileParsing) {
  const int levels = 60000;
  const std::string deep = std::string(levels, '[') + std::string(levels, ']');
  EXPECT_THAT(
      error_of([&] { parse_json(deep, "deep.json"); }),
      HasSubstr("deep.json: not valid JSON: arrays and objects nest deeper than 256 levels"));
  const std::string objects = [] {
    std::string s;
    for (int i = 0; i < 300; ++i) s += "{\"a\": ";
    return s + "1" + std::string(300, '}');
  }();
  EXPECT_THAT(error_of([&] { parse_json(objects, "o.json"); }), HasSubstr("nest deeper than 256"));
  EXPECT_NO_THROW(
      parse_json(std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']'), "ok.json"));
}

TEST(JsonReader, NodesNameThePointerAndTheExpectedType) {
  const nlohmann::json doc = parse_json(R"({"a": {"b": [1, "x", null]}, "s": "t"})", "n.json");
  const JsonNode root(doc, "n.json");
  EXPECT_EQ(root.at("a").at("b").at(0).number(), 1.0);
  EXPECT_EQ(root.string_at("s"), "t");
  EXPECT_FALSE(root.find("missing").has_value());
  EXPECT_THAT(error_of([&] { root.number_at("c"); }),
              HasSubstr("n.json: /c: key is missing; expected a number"));
  EXPECT_THAT(error_of([&] { root.at("a").at("b").at(1).number(); }),
              HasSubstr("n.json: /a/b/1: is a string; expected a number"));
  EXPECT_THAT(error_of([&] { root.at("a").at("b").at(2).string(); }),
              HasSubstr("n.json: /a/b/2: is null; expected a string"));
  EXPECT_THAT(error_of([&] { root.at("a").at("b").at(3); }),
              HasSubstr("n.json: /a/b: has 3 elements, no element 3"));
  EXPECT_THAT(error_of([&] { root.at("s").at("x"); }),
              HasSubstr("n.json: /s: is a string; expected an object"));
  EXPECT_THAT(error_of([&] { root.at("a").size(); }),
              HasSubstr("n.json: /a: is an object; expected an array"));
  const nlohmann::json list = nlohmann::json::array({1});
  EXPECT_THAT(error_of([&] { JsonNode(list, "r.json").at("k"); }),
              HasSubstr("r.json: (the document): is an array; expected an object"));
}

TEST(JsonReader, TextIsValidJsonForAnyString) {
  const nlohmann::ordered_json doc{
      {"bad", std::string("a\xff") + "b"}, {"nan", std::nan("")}, {"q", "\"\\\n"}};
  const std::string text = json_text(doc);
  EXPECT_EQ(text.back(), '\n');
  const nlohmann::json back = nlohmann::json::parse(text);
  EXPECT_EQ(back["bad"],
            "a\xef\xbf\xbd"
            "b");  // U+FFFD
  EXPECT_TRUE(back["nan"].is_null());
  EXPECT_EQ(back["q"], "\"\\\n");
}

TEST(JsonReader, NumbersAreFiniteAndInRange) {
  EXPECT_THAT(error_of([] { parse_json("{\n\"big\": 1e999}", "v.json"); }),
              HasSubstr("v.json: not valid JSON: number overflow parsing '1e999' at line 2; give "
                        "a finite"));
  nlohmann::json doc = parse_json(R"({"x": 2.5, "n": 12, "f": 12.0, "neg": -3})", "v.json");
  doc["big"] = std::numeric_limits<double>::infinity();  // only a program can put it there
  const JsonNode root(doc, "v.json");
  EXPECT_THAT(error_of([&] { root.number_at("big"); }),
              HasSubstr("v.json: /big: inf is not a finite number"));
  EXPECT_EQ(root.number_at("x", 0.0, 3.0), 2.5);
  EXPECT_THAT(error_of([&] { root.number_at("x", 0.0, 1.0); }),
              HasSubstr("v.json: /x: is 2.5; expected a number in [0, 1]"));
  EXPECT_EQ(root.integer_at("n", 0, 100), 12);
  EXPECT_EQ(root.integer_at("f", 0, 100), 12);
  EXPECT_THAT(error_of([&] { root.integer_at("x", 0, 100); }),
              HasSubstr("/x: is 2.5; expected an integer in [0, 100]"));
  EXPECT_THAT(error_of([&] { root.integer_at("neg", 0, 100); }),
              HasSubstr("/neg: is -3; expected an integer in [0, 100]"));
}

TEST(JsonReader, OversizeTextIsRefusedBeforeParsing) {
  EXPECT_THAT(error_of([] { parse_json(std::string(kMaxJsonBytes + 1, ' '), "big.json"); }),
              HasSubstr("big.json: 268435457 bytes, more than the 256 MiB"));
}

}  // namespace
}  // namespace silosense::io
