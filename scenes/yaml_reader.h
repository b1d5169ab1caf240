// The one checked reader of configuration files (scenes, sensor profiles). Every value is read
// through a YamlNode that knows its file, its position and its dotted path, so every problem is
// reported as one line and thrown as a SceneError:
//   FILE:LINE:COL: field: what is wrong
// LINE and COL are 1-based; `field` is the dotted path of the value, e.g. objects[3].box.size_m.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace vwc::scenes {

// The accepted range of a number: [min, max], or (min, max] when min_exclusive.
struct Bounds {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;

  static Bounds Any() { return {}; }
  static Bounds Positive() { return {0.0, std::numeric_limits<double>::infinity(), true}; }
  static Bounds NonNegative() { return {0.0, std::numeric_limits<double>::infinity(), false}; }
  static Bounds Between(double lo, double hi) { return {lo, hi, false}; }
};

// The message format of every configuration error, for errors found outside a YamlNode.
std::string ErrorMessage(const std::filesystem::path& file, int line, int column,
                         std::string_view field, std::string_view what);

class YamlNode {
 public:
  // Parses YAML text; syntax errors become SceneErrors at their position.
  static YamlNode Parse(const std::string& text, const std::filesystem::path& file_name);
  // Reads and parses a file; a file that cannot be read is a SceneError too.
  static YamlNode Load(const std::filesystem::path& path);

  const std::filesystem::path& File() const { return *file_; }
  const std::string& Field() const { return field_; }
  int Line() const { return mark_.line + 1; }
  int Column() const { return mark_.column + 1; }

  bool IsMap() const { return node_.IsMap(); }
  bool IsList() const { return node_.IsSequence(); }
  bool Has(std::string_view key) const;

  // A map's keys must all be in `allowed` (and appear once); throws at the first other one.
  void AllowKeys(std::initializer_list<std::string_view> allowed) const;
  void AllowKeys(const std::vector<std::string_view>& allowed) const;

  // Children: a required or optional map entry, the items of a list, the entries of a map.
  YamlNode Required(std::string_view key) const;
  std::optional<YamlNode> Optional(std::string_view key) const;
  std::vector<YamlNode> Items() const;
  std::vector<std::pair<std::string, YamlNode>> Entries() const;
  std::vector<YamlNode> Keys() const;  // a map's keys themselves, to point at a bad one

  // This node as a value of the given type (and range); throws if it is something else.
  double AsDouble(const Bounds& bounds = {}) const;
  int AsInt(const Bounds& bounds = {}) const;
  bool AsBool() const;
  std::string AsString() const;
  std::string AsChoice(std::initializer_list<std::string_view> choices) const;
  std::vector<double> AsDoubles(std::size_t min_count, std::size_t max_count,
                                const Bounds& bounds = {}) const;
  Eigen::Vector2d AsVector2(const Bounds& bounds = {}) const;
  Eigen::Vector3d AsVector3(const Bounds& bounds = {}) const;

  // Optional map entries with a fallback when the key is absent.
  double Double(std::string_view key, double fallback, const Bounds& bounds = {}) const;
  int Int(std::string_view key, int fallback, const Bounds& bounds = {}) const;
  bool Bool(std::string_view key, bool fallback) const;
  std::string String(std::string_view key, const std::string& fallback) const;

  // Throws SceneError "FILE:LINE:COL: field: what" at this node.
  [[noreturn]] void Fail(std::string_view what) const;

 private:
  YamlNode(YAML::Node node, std::string field, std::shared_ptr<const std::filesystem::path> file,
           YAML::Mark mark);
  YamlNode Child(const YAML::Node& node, std::string field) const;
  std::string ChildField(std::string_view key) const;
  std::string Describe() const;  // "a map", "a list", "'abc'", "nothing": for type errors
  void CheckBounds(double value, const Bounds& bounds) const;

  YAML::Node node_;
  std::string field_;                                  // dotted path; "" for the document
  std::shared_ptr<const std::filesystem::path> file_;  // shared by every node of one document
  YAML::Mark mark_;  // the node's position (its parent's if absent)
};

}  // namespace vwc::scenes
