#include "core/input/json_file.h"

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/input/input_checks.h"
#include "core/input/input_limits.h"

namespace vwc::input {

namespace {

using input::InputError;
using input::Printable;

// Line and column (1-based) of a byte offset.
std::pair<std::size_t, std::size_t> LineColumn(std::string_view text, std::size_t offset) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') ++line, column = 0;
    ++column;
  }
  return {line, column};
}

// What nlohmann's parse error says, without its prefix and the bytes it last read.
std::string ParseErrorWhat(const std::string& message) {
  std::string what = message;
  const std::size_t at = what.find(": ");
  if (at != std::string::npos && what.rfind("[json.exception", 0) == 0) what = what.substr(at + 2);
  const std::size_t last = what.find("; last read");
  if (last != std::string::npos) what = what.substr(0, last);
  return Printable(what, 160);
}

}  // namespace

nlohmann::ordered_json ParseJsonText(std::string_view text, const std::filesystem::path& file) {
  const std::string name = Printable(file.string(), 256);
  // the depth first: nlohmann's parser and its conversions recurse once per level
  if (input::JsonDepth(text) > input::kMaxJsonDepth)
    throw InputError(name + ": nested deeper than " + std::to_string(input::kMaxJsonDepth) +
                     " levels; not a file vwc wrote");
  try {
    return nlohmann::ordered_json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    const auto [line, column] = LineColumn(text, e.byte > 0 ? e.byte - 1 : 0);
    throw InputError(name + ":" + std::to_string(line) + ":" + std::to_string(column) +
                     ": syntax: not valid JSON (" + ParseErrorWhat(e.what()) + ")");
  } catch (const nlohmann::json::out_of_range&) {
    // 1e400 and the like (found by fuzz_json): nlohmann throws this one, not a parse_error
    throw InputError(name + ": syntax: a number too large for a double");
  }
}

nlohmann::ordered_json ReadJsonFile(const std::filesystem::path& file) {
  return ParseJsonText(input::ReadBoundedFile(file, input::kMaxTextFileBytes), file);
}

JsonDocument ReadJsonDocument(const std::filesystem::path& file) {
  JsonDocument d{file, input::ReadBoundedFile(file, input::kMaxTextFileBytes), {}};
  d.value = ParseJsonText(d.text, file);
  return d;
}

OrderedJsonIn JsonDocument::In() const { return {value, file, text}; }

// --- where a value starts in the text ------------------------------------------------------------

namespace {

// The text after the whitespace at `at`.
std::size_t SkipSpace(std::string_view text, std::size_t at) {
  while (at < text.size() &&
         (text[at] == ' ' || text[at] == '\t' || text[at] == '\n' || text[at] == '\r'))
    ++at;
  return at;
}

// The end of the string that starts at `at` (its opening quote): past its closing quote.
std::size_t SkipString(std::string_view text, std::size_t at) {
  for (++at; at < text.size(); ++at) {
    if (text[at] == '\\')
      ++at;  // an escape: the next byte is never the end
    else if (text[at] == '"')
      return at + 1;
  }
  return at;
}

// The end of the value that starts at `at`: a string, a nested object or array, a number or a
// literal (valid JSON: a number or literal ends at whitespace, ',', ']' or '}').
std::size_t SkipValue(std::string_view text, std::size_t at) {
  if (at >= text.size()) return at;
  if (text[at] == '"') return SkipString(text, at);
  if (text[at] != '{' && text[at] != '[') {
    while (at < text.size() && text[at] != ',' && text[at] != ']' && text[at] != '}' &&
           SkipSpace(text, at) == at)
      ++at;
    return at;
  }
  // nested: count the brackets outside strings
  int depth = 0;
  while (at < text.size()) {
    const char c = text[at];
    if (c == '"') {
      at = SkipString(text, at);
      continue;
    }
    if (c == '{' || c == '[') ++depth;
    if ((c == '}' || c == ']') && --depth == 0) return at + 1;
    ++at;
  }
  return at;
}

// The key of the quoted string [start, end) as nlohmann reads it (escapes decoded).
std::string KeyText(std::string_view text, std::size_t start, std::size_t end) {
  const std::string_view quoted = text.substr(start, end - start);
  if (quoted.find('\\') == std::string_view::npos)
    return std::string(quoted.substr(1, quoted.size() - 2));
  try {
    return nlohmann::json::parse(quoted).get<std::string>();
  } catch (const nlohmann::json::exception&) {
    return std::string(quoted);  // text that does not parse has no such key
  }
}

// The start of the value of `key` in the object at `at`: the last of repeated keys.
std::optional<std::size_t> MemberAt(std::string_view text, std::size_t at, const std::string& key) {
  if (at >= text.size() || text[at] != '{') return std::nullopt;
  std::optional<std::size_t> found;
  at = SkipSpace(text, at + 1);
  while (at < text.size() && text[at] == '"') {
    // "key" : value ,
    const std::size_t key_end = SkipString(text, at);
    const bool match = KeyText(text, at, key_end) == key;
    const std::size_t value = SkipSpace(text, SkipSpace(text, key_end) + 1);
    if (match) found = value;
    at = SkipSpace(text, SkipValue(text, value));
    if (at < text.size() && text[at] == ',') at = SkipSpace(text, at + 1);
  }
  return found;
}

// The start of item `index` of the array at `at`.
std::optional<std::size_t> ItemAt(std::string_view text, std::size_t at, std::size_t index) {
  if (at >= text.size() || text[at] != '[') return std::nullopt;
  at = SkipSpace(text, at + 1);
  for (std::size_t i = 0; at < text.size() && text[at] != ']'; ++i) {
    if (i == index) return at;
    const std::size_t end = SkipValue(text, at);
    if (end == at) return std::nullopt;  // not JSON: no value here
    at = SkipSpace(text, end);
    if (at < text.size() && text[at] == ',') at = SkipSpace(text, at + 1);
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::size_t> LocateJson(std::string_view text, const std::vector<JsonStep>& path) {
  // the document's value, after a byte order mark (nlohmann skips one) and whitespace
  std::optional<std::size_t> at = SkipSpace(text, text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0);
  // one step at a time
  for (const JsonStep& step : path) {
    if (const auto* key = std::get_if<std::string>(&step))
      at = MemberAt(text, *at, *key);
    else
      at = ItemAt(text, *at, std::get<std::size_t>(step));
    if (!at) return std::nullopt;
  }
  return at;
}

// --- typed reads ---------------------------------------------------------------------------------

namespace {

// What a value is, for "expected a number, got a text".
template <typename Json>
std::string KindOf(const Json& value) {
  if (value.is_string()) return "a text";
  if (value.is_array()) return "a list";
  if (value.is_object()) return "an object";
  if (value.is_boolean()) return value.template get<bool>() ? "true" : "false";
  if (value.is_null()) return "null";
  return "a number";
}

// The field's path as it reads: frames[3].gravity.
std::string FieldText(const std::vector<JsonStep>& path) {
  std::string out;
  for (const JsonStep& step : path) {
    if (const auto* key = std::get_if<std::string>(&step))
      out += (out.empty() ? "" : ".") + *key;
    else
      out += "[" + std::to_string(std::get<std::size_t>(step)) + "]";
  }
  return out;
}

// "FILE:LINE:COL: field: what", at where the value `at` leads to starts; "FILE: field: what"
// without text (or where the text has no such value).
[[noreturn]] void ThrowAt(const std::filesystem::path& file, std::string_view text,
                          const std::vector<JsonStep>& at, const std::string& field,
                          std::string_view what) {
  const std::string name = field.empty() ? "document" : field;
  const std::optional<std::size_t> offset = text.empty() ? std::nullopt : LocateJson(text, at);
  if (!offset) throw InputError(input::FieldMessage(file, name, what));
  const auto [line, column] = LineColumn(text, *offset);
  throw InputError(Printable(file.string(), 256) + ":" + std::to_string(line) + ":" +
                   std::to_string(column) + ": " + Printable(name, 128) + ": " +
                   Printable(what, 512));
}

}  // namespace

template <typename Json>
JsonAt<Json>::JsonAt(const JsonAt& parent, const Json& child, JsonStep step)
    : value(child), file(parent.file), text(parent.text), path(parent.path) {
  path.push_back(std::move(step));
}

template <typename Json>
std::string JsonAt<Json>::Field() const {
  return FieldText(path);
}

template <typename Json>
void JsonAt<Json>::Fail(std::string_view what) const {
  ThrowAt(file, text, path, Field(), what);
}

template <typename Json>
void JsonAt<Json>::FailMember(const char* key, std::string_view what) const {
  // at this object's opening brace
  std::vector<JsonStep> member = path;
  member.emplace_back(std::string(key));
  ThrowAt(file, text, path, FieldText(member), what);
}

template <typename Json>
JsonAt<Json> JsonAt<Json>::At(const char* key) const {
  if (!value.is_object())
    Fail("expected an object with \"" + std::string(key) + "\", got " + KindOf(value));
  const auto it = value.find(key);
  if (it == value.end()) FailMember(key, "missing");
  return {*this, *it, std::string(key)};
}

template <typename Json>
JsonAt<Json> JsonAt<Json>::At(std::size_t index) const {
  if (index >= Size()) Fail("has no item " + std::to_string(index));
  return {*this, value[index], index};
}

template <typename Json>
std::size_t JsonAt<Json>::Size() const {
  if (!value.is_array()) Fail("expected a list, got " + KindOf(value));
  return value.size();
}

template <typename Json>
double JsonAt<Json>::Number(double max_abs) const {
  if (!value.is_number()) Fail("expected a number, got " + KindOf(value));
  const double x = value.template get<double>();
  if (!(std::abs(x) <= max_abs))
    Fail(input::ShortNumber(x) + " is out of range (at most " + input::ShortNumber(max_abs) +
         " in magnitude)");
  return x;
}

template <typename Json>
std::int64_t JsonAt<Json>::Integer(std::int64_t min, std::int64_t max) const {
  const std::string expected =
      "expected a whole number between " + std::to_string(min) + " and " + std::to_string(max);
  if (!value.is_number()) Fail(expected + ", got " + KindOf(value));
  // written as a whole number: compared exactly, beyond a double's 53 bits too
  if (value.is_number_unsigned()) {
    const auto u = value.template get<std::uint64_t>();
    if (max < 0 || u > static_cast<std::uint64_t>(max) || static_cast<std::int64_t>(u) < min)
      Fail(expected + ", got " + std::to_string(u));
    return static_cast<std::int64_t>(u);
  }
  if (value.is_number_integer()) {
    const auto n = value.template get<std::int64_t>();
    if (n < min || n > max) Fail(expected + ", got " + std::to_string(n));
    return n;
  }
  // written with a fraction or exponent (3.0, 1e300): whole and in range, never a cast past it
  const double x = value.template get<double>();
  if (x != std::floor(x) || x < static_cast<double>(min) || x > static_cast<double>(max) ||
      std::abs(x) >= 0x1p63)
    Fail(expected + ", got " + input::ShortNumber(x));
  return static_cast<std::int64_t>(x);
}

template <typename Json>
std::int64_t JsonAt<Json>::Count() const {
  return Integer(0, kMaxJsonCount);
}

template <typename Json>
std::uint64_t JsonAt<Json>::Unsigned() const {
  // unsigned as parsed; a signed integer >= 0 as made in memory
  const bool whole = value.is_number_integer() &&
                     (value.is_number_unsigned() || value.template get<std::int64_t>() >= 0);
  if (!whole)
    Fail("expected a whole number >= 0, got " +
         (value.is_number() ? input::ShortNumber(value.template get<double>()) : KindOf(value)));
  return value.template get<std::uint64_t>();
}

template <typename Json>
std::string JsonAt<Json>::String() const {
  if (!value.is_string()) Fail("expected a text, got " + KindOf(value));
  // a file name, a scene name: the C library would cut it at a NUL, so none is read
  const std::string text = value.template get<std::string>();
  if (text.find('\0') != std::string::npos) Fail("a text with a NUL byte (\\u0000)");
  return text;
}

template <typename Json>
std::string JsonAt<Json>::RelativePath() const {
  std::string path = String();
  if (path.empty()) return path;
  if (const std::string why = input::RelativePathProblem(path); !why.empty()) Fail(why);
  return path;
}

template <typename Json>
bool JsonAt<Json>::Bool() const {
  if (!value.is_boolean()) Fail("expected true or false, got " + KindOf(value));
  return value.template get<bool>();
}

template struct JsonAt<nlohmann::json>;
template struct JsonAt<nlohmann::ordered_json>;

}  // namespace vwc::input
