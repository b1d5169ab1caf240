#include "eval/json_file.h"

#include <cmath>
#include <limits>

#include "scenes/input_checks.h"
#include "scenes/input_limits.h"

namespace vwc::eval {

namespace {

using scenes::InputError;
using scenes::Printable;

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
  if (scenes::JsonDepth(text) > scenes::kMaxJsonDepth)
    throw InputError(name + ": nested deeper than " + std::to_string(scenes::kMaxJsonDepth) +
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
  return ParseJsonText(scenes::ReadBoundedFile(file, scenes::kMaxTextFileBytes), file);
}

template <typename Json>
void JsonAt<Json>::Fail(std::string_view what) const {
  throw InputError(scenes::FieldMessage(file, field.empty() ? "document" : field, what));
}

template <typename Json>
JsonAt<Json> JsonAt<Json>::At(const char* key) const {
  const std::string child = field.empty() ? key : field + "." + key;
  if (!value.is_object()) Fail("expected an object with \"" + std::string(key) + "\"");
  const auto it = value.find(key);
  if (it == value.end()) JsonAt{value, file, child}.Fail("missing");
  return {*it, file, child};
}

template <typename Json>
JsonAt<Json> JsonAt<Json>::At(std::size_t index) const {
  if (index >= Size()) Fail("has no item " + std::to_string(index));
  return {value[index], file, field + "[" + std::to_string(index) + "]"};
}

template <typename Json>
std::size_t JsonAt<Json>::Size() const {
  if (!value.is_array()) Fail("expected a list");
  return value.size();
}

template <typename Json>
double JsonAt<Json>::Number(double max_abs) const {
  if (!value.is_number()) Fail("expected a number");
  const double x = value.template get<double>();
  if (!(std::abs(x) <= max_abs))
    Fail(scenes::ShortNumber(x) + " is out of range (at most " + scenes::ShortNumber(max_abs) +
         " in magnitude)");
  return x;
}

template <typename Json>
std::int64_t JsonAt<Json>::Integer(std::int64_t min, std::int64_t max) const {
  // a whole number, also when written 3.0; never a cast of 1e300
  const double x = Number();
  if (x != std::floor(x) || x < static_cast<double>(min) || x > static_cast<double>(max))
    Fail("expected a whole number between " + std::to_string(min) + " and " + std::to_string(max) +
         ", got " + scenes::ShortNumber(x));
  return value.is_number_integer() ? value.template get<std::int64_t>()
                                   : static_cast<std::int64_t>(x);
}

template <typename Json>
std::uint64_t JsonAt<Json>::Unsigned() const {
  if (!value.is_number_unsigned()) Fail("expected a whole number >= 0");
  return value.template get<std::uint64_t>();
}

template <typename Json>
std::string JsonAt<Json>::String() const {
  if (!value.is_string()) Fail("expected a text");
  return value.template get<std::string>();
}

template struct JsonAt<nlohmann::json>;
template struct JsonAt<nlohmann::ordered_json>;

}  // namespace vwc::eval
