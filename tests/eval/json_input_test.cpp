// Issue 13: the checked JSON reader (core/input/json_file.h) and the baseline file on it: every bad
// input is one located line, never nlohmann's exception text or a stack overflow.
#include <gtest/gtest.h>

#include <string>

#include "core/input/input_checks.h"
#include "core/input/json_file.h"
#include "eval/baseline.h"
#include "tests/input_error_message.h"

namespace vwc::eval {
namespace {

std::string BaselineError(const std::string& text) {
  return MessageOf([&] {
    BaselineFromJson(nlohmann::json(input::ParseJsonText(text, "b.json")), "b.json", text);
  });
}

// The offset LocateJson finds for `path` in `text`, or -1 for none.
long Located(std::string_view text, const std::vector<input::JsonStep>& path) {
  const std::optional<std::size_t> at = input::LocateJson(text, path);
  return at ? static_cast<long>(*at) : -1;
}

// The message of reading `read` from `text` as the document f.json.
template <typename Read>
std::string ReadError(const std::string& text, Read read) {
  const std::filesystem::path file = "f.json";
  const nlohmann::ordered_json j = input::ParseJsonText(text, file);
  return MessageOf([&] { read(input::OrderedJsonIn(j, file, text)); });
}

TEST(ParseJsonText, SyntaxErrorsAreLocatedWithoutTheBytesRead) {
  // line 2, column 9: the 'x' nlohmann stopped at; its "last read" bytes are not echoed
  EXPECT_EQ(MessageOf([] { input::ParseJsonText("{\n  \"a\": x}", "f.json"); }),
            "f.json:2:8: syntax: not valid JSON (syntax error while parsing value - invalid "
            "literal)");
}

TEST(ParseJsonText, NumbersBeyondADoubleAreErrors) {
  // nlohmann's out_of_range.406 escaped every handler (found by fuzz_json)
  EXPECT_EQ(MessageOf([] { input::ParseJsonText("[1e400]", "f.json"); }),
            "f.json: syntax: a number too large for a double");
}

TEST(ParseJsonText, DeepNestingIsRefusedBeforeParsing) {
  // the campaign's 100 000-deep array overflowed the stack
  EXPECT_EQ(MessageOf([] { input::ParseJsonText(std::string(100000, '['), "f.json"); }),
            "f.json: nested deeper than 64 levels; not a file vwc wrote");  // kMaxJsonDepth
  EXPECT_EQ(MessageOf([] {
              input::ParseJsonText(std::string(64, '[') + std::string(64, ']'), "f.json");
            }),
            "");  // 64 levels are allowed
}

TEST(BaselineFromJson, WrongTypesNameTheFieldAndItsPosition) {
  // nlohmann's type_error.302 said "type must be number, but is string" and nothing else; each
  // position is the value's first byte on line 1
  EXPECT_EQ(BaselineError(R"({"frames_limit": "8"})"),
            "b.json:1:18: frames_limit: expected a whole number between 0 and 1000000000, got a "
            "text");
  EXPECT_EQ(BaselineError(R"({"frames_limit": 8, "seed": -1})"),
            "b.json:1:29: seed: expected a whole number >= 0, got -1");
  // line 2 "  "scenes": {"a": {"combined": {"floor_iou": "high"}}}}": "high" at column 46
  EXPECT_EQ(BaselineError("{\"frames_limit\": 8, \"seed\": 1, \"seeds\": 1, \"tolerance\": {},\n"
                          "  \"scenes\": {\"a\": {\"combined\": {\"floor_iou\": \"high\"}}}}"),
            "b.json:2:46: scenes.a.combined.floor_iou: expected a number, got a text");
  EXPECT_EQ(BaselineError(R"({"frames_limit": 8, "seed": 1, "seeds": 1, "tolerance": {},
                              "scenes": {"a": {"combined": {"speed": 1}}}})"),
            // line 2: 30 spaces, then "scenes" ... the 1 of speed at column 70
            "b.json:2:70: scenes.a.combined.speed: unknown metric");
  EXPECT_EQ(BaselineError(R"({"frames_limit": 1e300, "seed": 1})"),
            "b.json:1:18: frames_limit: expected a whole number between 0 and 1000000000, got "
            "1e+300");
  // a missing field at its object's opening brace (line 1, column 1)
  EXPECT_EQ(BaselineError(R"({"frames_limit": 8})"), "b.json:1:1: seed: missing");
}

TEST(BaselineFromJson, ItsSensorAblationIsCheckedBeforeTheRun) {
  // the comparison after the run read it with nlohmann's .at(): a bad one failed only then
  const std::string head = R"({"frames_limit": 8, "seed": 1, "seeds": 1, "sensor_ablation": )";
  // line 1: the ablation's '{' at column 63, "no" at column 102
  EXPECT_EQ(BaselineError(head + R"({"full": {}}, "tolerance": {}, "scenes": {}})"),
            "b.json:1:63: sensor_ablation.effects: missing");
  EXPECT_EQ(BaselineError(head + R"({"effects": [{"effect": "x", "active": "no"}]}})"),
            "b.json:1:102: sensor_ablation.effects[0].active: expected true or false, got a text");
}

TEST(BaselineFromJson, MadeInMemoryHasNoPosition) {
  // without the text there is nothing to point at: FILE: field: what
  EXPECT_EQ(MessageOf([] {
              BaselineFromJson({{"frames_limit", "8"}}, "b.json");
            }),
            "b.json: frames_limit: expected a whole number between 0 and 1000000000, got a text");
}

TEST(LocateJson, FindsNestedObjectsAndArrays) {
  const std::string text = R"({"a": {"b": [1, {"c": 2}]}})";
  EXPECT_EQ(Located(text, {}), 0);                                // the document: its first byte
  EXPECT_EQ(Located(text, {"a"}), 6);                             // the '{' after "a":
  EXPECT_EQ(Located(text, {"a", "b"}), 12);                       // the '['
  EXPECT_EQ(Located(text, {"a", "b", std::size_t{0}}), 13);       // the 1
  EXPECT_EQ(Located(text, {"a", "b", std::size_t{1}, "c"}), 22);  // the 2
  EXPECT_EQ(Located(" \n\t[true, null]", {std::size_t{1}}), 10);  // after leading space
  EXPECT_EQ(Located("\xEF\xBB\xBF{\"k\": 1}", {"k"}), 9);         // after a byte order mark
}

TEST(LocateJson, SkipsStringsWithBracesQuotesAndEscapes) {
  // the strings hold } { [ ", an escaped backslash before the closing quote, and a key "b"
  const std::string text = R"({"x": "}{[\"", "y": ["\\", "b", {"z": "]"}], "b": 7})";
  EXPECT_EQ(nlohmann::json::parse(text)["b"], 7);  // the text is JSON
  EXPECT_EQ(Located(text, {"b"}), 50);
  EXPECT_EQ(Located(text, {"y", std::size_t{2}, "z"}), 38);
}

TEST(LocateJson, RepeatedKeysAreTheLastAsNlohmannKeepsIt) {
  const std::string text = R"({"k": 1, "k": 22})";
  EXPECT_EQ(nlohmann::json::parse(text)["k"], 22);  // nlohmann keeps the last
  EXPECT_EQ(nlohmann::ordered_json::parse(text)["k"], 22);
  EXPECT_EQ(Located(text, {"k"}), 14);
}

TEST(LocateJson, KeysAreComparedDecoded) {
  // "a\u0062" is the key "ab"
  EXPECT_EQ(Located(R"({"a\u0062": 5})", {"ab"}), 12);
}

TEST(LocateJson, AbsentValuesAreNotFound) {
  EXPECT_EQ(Located(R"({"a": 1})", {"b"}), -1);
  EXPECT_EQ(Located(R"([1, 2])", {std::size_t{2}}), -1);
  EXPECT_EQ(Located(R"({"a": 1})", {std::size_t{0}}), -1);  // not an array
  EXPECT_EQ(Located("[}", {std::size_t{1}}), -1);           // text that is not JSON ends the walk
}

TEST(JsonAt, FieldErrorsCarryTheValuesPosition) {
  const std::string text = "{\n  \"a\": {\n    \"b\": \"x\",\n    \"n\": [1, -2]\n  }\n}\n";
  // line 3 "    "b": "x",": the text starts at column 10
  EXPECT_EQ(ReadError(text, [](const input::OrderedJsonIn& in) { in.At("a").At("b").Number(); }),
            "f.json:3:10: a.b: expected a number, got a text");
  // line 4 "    "n": [1, -2]": -2 at column 14
  EXPECT_EQ(
      ReadError(text, [](const input::OrderedJsonIn& in) { in.At("a").At("n").At(1).Count(); }),
      "f.json:4:14: a.n[1]: expected a whole number between 0 and 9007199254740992, got -2");
  // a missing member at its object's brace: line 2 "  "a": {", column 8
  EXPECT_EQ(ReadError(text, [](const input::OrderedJsonIn& in) { in.At("a").At("c"); }),
            "f.json:2:8: a.c: missing");
  // an item past the end at its list: line 4, column 10
  EXPECT_EQ(ReadError(text, [](const input::OrderedJsonIn& in) { in.At("a").At("n").At(2); }),
            "f.json:4:10: a.n: has no item 2");
}

TEST(JsonAt, CountsAreWholeNumbersUpToTwoToThe53) {
  // 2^53 = 9007199254740992 is a count; 2^53 + 2 is not (every double above 2^53 is even)
  EXPECT_EQ(ReadError("[9007199254740992]",
                      [](const input::OrderedJsonIn& in) { in.At(std::size_t{0}).Count(); }),
            "");
  EXPECT_EQ(ReadError("[9007199254740994]",
                      [](const input::OrderedJsonIn& in) { in.At(std::size_t{0}).Count(); }),
            "f.json:1:2: [0]: expected a whole number between 0 and 9007199254740992, got "
            "9007199254740994");
  EXPECT_EQ(
      ReadError("[2.5]", [](const input::OrderedJsonIn& in) { in.At(std::size_t{0}).Count(); }),
      "f.json:1:2: [0]: expected a whole number between 0 and 9007199254740992, got 2.5");
}

TEST(JsonAt, RawBytesInFieldNamesAreEscaped) {
  const nlohmann::json j = {{"a\x1b", 1}};
  const std::filesystem::path file = "f.json";
  const input::JsonIn in{j, file};
  EXPECT_EQ(MessageOf([&] { in.At("a\x1b").String(); }),
            "f.json: a\\x1B: expected a text, got a number");
}

}  // namespace
}  // namespace vwc::eval
