// The one checked way to read a JSON input (frames.json, baselines, reports, the real recordings'
// manifest): a regular file within core/input/input_limits.h, nested at most kMaxJsonDepth deep
// (nlohmann's parser recurses), and typed reads that name the field. Every problem is one line,
// thrown as input::InputError:
//   FILE:LINE:COL: syntax: what is wrong      (a parse error, at its position)
//   FILE:LINE:COL: field.path: what is wrong  (a missing field or a value of the wrong type, at
//                                             the value; a missing one at its object's brace)
//   FILE: field.path: what is wrong           (the same for a document made in memory, no text)
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace vwc::input {

// Parses JSON text; `file` names it in the messages. Throws input::InputError.
nlohmann::ordered_json ParseJsonText(std::string_view text, const std::filesystem::path& file);
// Reads and parses a JSON file. Throws input::InputError.
nlohmann::ordered_json ReadJsonFile(const std::filesystem::path& file);

// A step into a document: an object's key or an array's index.
using JsonStep = std::variant<std::string, std::size_t>;
// The byte offset in `text` (JSON that parses) where the value at `path` starts; of repeated
// keys the last (the one nlohmann keeps). nullopt when the text has no such value.
std::optional<std::size_t> LocateJson(std::string_view text, const std::vector<JsonStep>& path);

template <typename Json>
struct JsonAt;

// A file's text and its parsed value, kept together so that field errors carry positions.
struct JsonDocument {
  std::filesystem::path file;
  std::string text;
  nlohmann::ordered_json value;

  JsonAt<nlohmann::ordered_json> In() const;  // refers to this document: keep it alive
};
// Reads and parses a JSON file, keeping its text. Throws input::InputError.
JsonDocument ReadJsonDocument(const std::filesystem::path& file);

// A value inside a parsed document with the file, the text (empty for a document made in memory)
// and the path it came from.
template <typename Json>
struct JsonAt {
  // The document itself; `text` must outlive it (and every value read from it).
  JsonAt(const Json& document, const std::filesystem::path& file, std::string_view text = {})
      : value(document), file(file), text(text) {}

  const Json& value;
  const std::filesystem::path& file;
  std::string_view text;       // the document's text, "" when it was made in memory
  std::vector<JsonStep> path;  // from the document to value: frames, 3, gravity

  std::string Field() const;  // "frames[3].gravity"; "" for the document
  [[noreturn]] void Fail(std::string_view what) const;
  // A problem of member `key` (one that is missing) reported at this object.
  [[noreturn]] void FailMember(const char* key, std::string_view what) const;
  // A required member of an object ("missing" is reported at the object).
  JsonAt At(const char* key) const;
  JsonAt At(std::size_t index) const;  // an item of an array (checked)
  bool Has(const char* key) const { return value.is_object() && value.contains(key); }
  std::size_t Size() const;  // of an array; fails for anything else

  // The value as a finite number with |x| <= max_abs, a whole number in [min, max], a count
  // (0 to 2^53, every one exact in a double), a seed (>= 0), a text (without a NUL byte, which
  // a file name would be cut at), true or false.
  double Number(double max_abs = 1e300) const;
  std::int64_t Integer(std::int64_t min, std::int64_t max) const;
  std::int64_t Count() const;
  std::uint64_t Unsigned() const;
  std::string String() const;
  // A text naming a file inside the document's own folder ("" for none): relative, no "..", each
  // component a plain file name (input::RelativePathProblem); never outside the folder.
  std::string RelativePath() const;
  bool Bool() const;

 private:
  JsonAt(const JsonAt& parent, const Json& child, JsonStep step);
};

using JsonIn = JsonAt<nlohmann::json>;
using OrderedJsonIn = JsonAt<nlohmann::ordered_json>;

// The largest count a JSON number holds exactly (2^53).
inline constexpr std::int64_t kMaxJsonCount = std::int64_t{1} << 53;

}  // namespace vwc::input
