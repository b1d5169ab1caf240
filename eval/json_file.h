// The one checked way to read a JSON input (frames.json, baselines, reports, the real recordings'
// manifest): a regular file within scenes/input_limits.h, nested at most kMaxJsonDepth deep
// (nlohmann's parser recurses), and typed reads that name the field. Every problem is one line,
// thrown as scenes::InputError:
//   FILE:LINE:COL: syntax: what is wrong      (a parse error, at its position)
//   FILE: field.path: what is wrong           (a missing field or a value of the wrong type)
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace vwc::eval {

// Parses JSON text; `file` names it in the messages. Throws scenes::InputError.
nlohmann::ordered_json ParseJsonText(std::string_view text, const std::filesystem::path& file);
// Reads and parses a JSON file. Throws scenes::InputError.
nlohmann::ordered_json ReadJsonFile(const std::filesystem::path& file);

// A value inside a parsed document with the file and dotted field path it came from.
template <typename Json>
struct JsonAt {
  const Json& value;
  const std::filesystem::path& file;
  std::string field;  // "frames[3].gravity"; "" for the document

  [[noreturn]] void Fail(std::string_view what) const;
  // A required member of an object.
  JsonAt At(const char* key) const;
  JsonAt At(std::size_t index) const;  // an item of an array (checked)
  bool Has(const char* key) const { return value.is_object() && value.contains(key); }
  std::size_t Size() const;  // of an array; fails for anything else

  // The value as a finite number with |x| <= max_abs, a whole number in [min, max], a text.
  double Number(double max_abs = 1e300) const;
  std::int64_t Integer(std::int64_t min, std::int64_t max) const;
  std::uint64_t Unsigned() const;
  std::string String() const;
};

using JsonIn = JsonAt<nlohmann::json>;
using OrderedJsonIn = JsonAt<nlohmann::ordered_json>;

}  // namespace vwc::eval
