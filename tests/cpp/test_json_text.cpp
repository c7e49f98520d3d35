// check_json_text: what every policy reader refuses before its JSON parser
// (BOM, bytes that are not UTF-8, nesting bombs), and excerpt, the echo of
// input in messages.
#include <gtest/gtest.h>

#include <string>

#include "treevo/json_text.hpp"
#include "treevo/limits.hpp"
#include "treevo/spec_reader.hpp"

namespace treevo {
namespace {

std::string problem(const std::string& text) {
  try {
    check_json_text(text);
  } catch (const SpecError& e) {
    return e.what();
  }
  return "accepted";
}

std::string nested(int levels, const std::string& open = "[", const std::string& close = "]") {
  std::string text;
  for (int i = 0; i < levels; ++i) text += open;
  text += "0";
  for (int i = 0; i < levels; ++i) text += close;
  return text;
}

TEST(JsonText, AcceptsOrdinaryJsonAndLeavesSyntaxToTheParser) {
  EXPECT_EQ(problem(R"({"a": [1, 2, {"b": "caf\u00e9 \"{[" }]})"), "accepted");
  EXPECT_EQ(problem("{\"name\": \"caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x8C\xB2\"}"), "accepted");  // 2-, 3-, 4-byte UTF-8
  EXPECT_EQ(problem("]]]} not json"), "accepted");
  EXPECT_EQ(problem(""), "accepted");
}

TEST(JsonText, RejectsAByteOrderMark) {
  EXPECT_EQ(problem("\xEF\xBB\xBF{}"),
            "expected JSON text without a byte order mark, got a UTF-8 BOM (EF BB BF) at the start");
}

TEST(JsonText, RejectsBytesThatAreNotUtf8WithTheirLineAndColumn) {
  EXPECT_EQ(problem("{\n  \"a\": \"x\xFFy\"}"), "expected UTF-8 text, got byte 0xff at line 2, column 10");
  EXPECT_EQ(problem("\xC0\xAF"), "expected UTF-8 text, got byte 0xc0 at line 1, column 1");  // overlong '/'
  EXPECT_EQ(problem("\"\xED\xA0\x80\""), "expected UTF-8 text, got byte 0xed at line 1, column 2");  // a surrogate
  EXPECT_EQ(problem("\"\xE2\x82\""), "expected UTF-8 text, got byte 0xe2 at line 1, column 2");  // cut short
  EXPECT_EQ(problem("\"\xF4\x90\x80\x80\""), "expected UTF-8 text, got byte 0xf4 at line 1, column 2");  // > U+10FFFF
}

TEST(JsonText, AcceptsTheDeepestAllowedNesting) {
  EXPECT_EQ(problem(nested(kMaxNesting)), "accepted");
  EXPECT_EQ(problem("{\"s\": \"" + std::string(100000, '[') + "\"}"), "accepted");  // brackets in a string
}

TEST(JsonText, RejectsDeeperNestingNamingTheTopLevelField) {
  const std::string message = "expected at most " + std::to_string(kMaxNesting) +
                              " nested levels of objects and arrays, got more";
  EXPECT_EQ(problem(nested(kMaxNesting + 1)), "[0]: " + message);
  EXPECT_EQ(problem("[1, 2, " + nested(100000) + "]"), "[2]: " + message);
  EXPECT_EQ(problem(R"({"format": "x", "tree": )" + nested(100000, R"({"left": )", "}") + "}"), "tree: " + message);
  // Escaped quotes in a string do not end it.
  EXPECT_EQ(problem(R"({"a": "\"{{{", "b\"": )" + nested(kMaxNesting) + "}"), "b\\\": " + message);
}

TEST(JsonText, RejectsAKeyTwiceNamingTheObjectItIsIn) {
  const std::string twice = "expected each key once in an object, got ";
  EXPECT_EQ(problem(R"({"format": "x", "format": "y"})"), twice + "\"format\" twice");
  EXPECT_EQ(problem(R"({"tree": {"left": {"weights": [1], "weights": [-1]}}})"),
            "tree.left: " + twice + "\"weights\" twice");
  EXPECT_EQ(problem(R"({"a": [{}, {"b": 1, "b": 2}]})"), "a[1]: " + twice + "\"b\" twice");
  // Compared as the parsers decode them: an escape is the character it stands for.
  EXPECT_EQ(problem(R"({"ab": 1, "a\u0062": 2})"), twice + "\"a\\u0062\" twice");
  EXPECT_EQ(problem(R"({"q\"": 1, "q\u0022": 2})"), twice + "\"q\\u0022\" twice");
  EXPECT_EQ(problem(R"({"a\tb/": 1, "a\u0009b\/": 2})"), twice + "\"a\\u0009b\\/\" twice");
}

TEST(JsonText, AcceptsTheSameKeyInDifferentObjects) {
  EXPECT_EQ(problem(R"({"left": {"weights": [1]}, "right": {"weights": [1]}, "weights": [[{"weights": 0}]]})"),
            "accepted");
  EXPECT_EQ(problem(R"({"a": 1, "A": 2, "a ": 3, "\"a": 4, "b": "a", "c": ["a", "a"]})"), "accepted");
}

TEST(Excerpt, KeepsShortPrintableTextAndEscapesTheRest) {
  EXPECT_EQ(excerpt("abc"), "abc");
  EXPECT_EQ(excerpt(std::string("a\0b", 3)), "a\\x00b");  // a NUL neither ends nor vanishes
  EXPECT_EQ(excerpt("tab\there\nand \x7f \xFF"), "tab\\there\\nand \\x7f \\xff");
  EXPECT_EQ(excerpt("caf\xC3\xA9"), "caf\xC3\xA9");
}

TEST(Excerpt, CutsLongTextWithItsLength) {
  EXPECT_EQ(excerpt(std::string(5000, '9')), std::string(40, '9') + "... (5000 bytes)");
  EXPECT_EQ(excerpt(std::string(40, '9')), std::string(40, '9'));
  EXPECT_EQ(excerpt("abcdef", 3), "abc... (6 bytes)");
  // Characters, not bytes: a multi-byte character is never split.
  EXPECT_EQ(excerpt("\xC3\xA9\xC3\xA9\xC3\xA9", 2), "\xC3\xA9\xC3\xA9... (6 bytes)");
}

}  // namespace
}  // namespace treevo
