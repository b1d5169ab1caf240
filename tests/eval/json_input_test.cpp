// Issue 13: the checked JSON reader (eval/json_file.h) and the baseline file on it: every bad
// input is one located line, never nlohmann's exception text or a stack overflow.
#include <gtest/gtest.h>

#include <string>

#include "eval/baseline.h"
#include "eval/json_file.h"
#include "scenes/input_checks.h"
#include "tests/input_error_message.h"

namespace vwc::eval {
namespace {

std::string BaselineError(const std::string& text) {
  return MessageOf(
      [&] { BaselineFromJson(nlohmann::json(ParseJsonText(text, "b.json")), "b.json"); });
}

TEST(ParseJsonText, SyntaxErrorsAreLocatedWithoutTheBytesRead) {
  // line 2, column 9: the 'x' nlohmann stopped at; its "last read" bytes are not echoed
  EXPECT_EQ(MessageOf([] { ParseJsonText("{\n  \"a\": x}", "f.json"); }),
            "f.json:2:8: syntax: not valid JSON (syntax error while parsing value - invalid "
            "literal)");
}

TEST(ParseJsonText, NumbersBeyondADoubleAreErrors) {
  // nlohmann's out_of_range.406 escaped every handler (found by fuzz_json)
  EXPECT_EQ(MessageOf([] { ParseJsonText("[1e400]", "f.json"); }),
            "f.json: syntax: a number too large for a double");
}

TEST(ParseJsonText, DeepNestingIsRefusedBeforeParsing) {
  // the campaign's 100 000-deep array overflowed the stack
  EXPECT_EQ(MessageOf([] { ParseJsonText(std::string(100000, '['), "f.json"); }),
            "f.json: nested deeper than 64 levels; not a file vwc wrote");  // kMaxJsonDepth
  EXPECT_EQ(MessageOf([] { ParseJsonText(std::string(64, '[') + std::string(64, ']'), "f.json"); }),
            "");  // 64 levels are allowed
}

TEST(BaselineFromJson, WrongTypesNameTheField) {
  // nlohmann's type_error.302 said "type must be number, but is string" and nothing else
  EXPECT_EQ(BaselineError(R"({"frames_limit": "8"})"), "b.json: frames_limit: expected a number");
  EXPECT_EQ(BaselineError(R"({"frames_limit": 8, "seed": -1})"),
            "b.json: seed: expected a whole number >= 0");
  EXPECT_EQ(BaselineError(R"({"frames_limit": 8, "seed": 1, "seeds": 1, "tolerance": {},
                              "scenes": {"a": {"combined": {"floor_iou": "high"}}}})"),
            "b.json: scenes.a.combined.floor_iou: expected a number");
  EXPECT_EQ(BaselineError(R"({"frames_limit": 8, "seed": 1, "seeds": 1, "tolerance": {},
                              "scenes": {"a": {"combined": {"speed": 1}}}})"),
            "b.json: scenes.a.combined.speed: unknown metric");
  EXPECT_EQ(BaselineError(R"({"frames_limit": 1e300, "seed": 1})"),
            "b.json: frames_limit: expected a whole number between 0 and 1000000000, got 1e+300");
}

TEST(JsonAt, RawBytesInFieldNamesAreEscaped) {
  const nlohmann::json j = {{"a\x1b", 1}};
  const JsonIn in{j, "f.json", ""};
  EXPECT_EQ(MessageOf([&] { in.At("a\x1b").String(); }), "f.json: a\\x1B: expected a text");
}

}  // namespace
}  // namespace vwc::eval
