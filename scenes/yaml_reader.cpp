#include "scenes/yaml_reader.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "core/input/input_checks.h"
#include "core/input/input_limits.h"
#include "scenes/scene_file.h"

namespace vwc::scenes {

namespace {

// A number as a user wrote it: shortest round-trip-ish form, no trailing zeros.
std::string FormatNumber(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

// One line: newlines inside a message would break the FILE:LINE:COL contract.
std::string OneLine(std::string_view text) {
  std::string s(text);
  std::replace(s.begin(), s.end(), '\n', ' ');
  return input::Printable(s, 512);
}

// "a, b or c" for messages that list the accepted words.
std::string JoinChoices(const std::vector<std::string_view>& words) {
  std::string s;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i > 0) s += i + 1 == words.size() ? " or " : ", ";
    s += words[i];
  }
  return s;
}

// A plain scalar, untagged and unquoted: quoted text, or `!!str 15`, is a string even when it
// looks like a number ("?" is yaml-cpp's tag of a plain scalar).
bool IsPlainScalar(const YAML::Node& node) { return node.IsScalar() && node.Tag() == "?"; }

// The line (1-based) where a second document starts, 0 if there is none: a `---` after content,
// or content after a `...` (markers are three dashes or dots at the start of a line, then a blank
// or the line's end; YAML allows them nowhere else at column 0).
int SecondDocumentLine(std::string_view text) {
  bool content = false, ended = false;
  int line_no = 0;
  for (std::size_t start = 0; start < text.size(); ++line_no) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string_view line = text.substr(start, end - start);
    start = end + 1;
    const std::string_view head = line.substr(0, 3);
    const bool marker = (head == "---" || head == "...") &&
                        (line.size() == 3 || std::isspace(static_cast<unsigned char>(line[3])));
    // content: anything but blanks, a comment, or a directive before the first document
    const std::string_view rest = marker ? line.substr(3) : line;
    const std::size_t first = rest.find_first_not_of(" \t\r");
    const bool has_content = first != std::string_view::npos && rest[first] != '#' &&
                             !(!content && !marker && rest[0] == '%');
    if (marker && head == "---" && content) return line_no + 1;
    if (marker && head == "...") ended = content;
    if (!marker && has_content && ended) return line_no + 1;
    if (!(marker && head == "...")) content |= has_content;
  }
  return 0;
}

// Where a quoted scalar opens that never closes (yaml-cpp 0.7 lets it run to the end of the file,
// swallowing every later key, and the error then names one of those as missing): {line, column}
// of the quote, 1-based, or {0, 0}. A quote opens a scalar only where a value starts (after ": ",
// "- ", "[", "{", "," or at a line's first non-blank), as in YAML; comments are skipped.
std::pair<int, int> UnclosedQuote(std::string_view text) {
  char quote = 0;  // the open quote, 0 outside one
  int line = 1, column = 0, open_line = 0, open_column = 0;
  char before = '\n';  // the last character outside a quote that is not a blank
  bool comment = false, blank_before = true;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    ++column;
    if (c == '\n') {
      ++line, column = 0, comment = false;
      if (!quote) before = '\n', blank_before = true;
      continue;
    }
    if (comment) continue;
    if (quote == '"') {
      if (c == '\\')
        ++i, ++column;  // an escape: the next character is part of the scalar
      else if (c == '"')
        quote = 0, before = '"';
      continue;
    }
    if (quote == '\'') {
      if (c == '\'' && i + 1 < text.size() && text[i + 1] == '\'')
        ++i, ++column;  // '' is a '
      else if (c == '\'')
        quote = 0, before = '\'';
      continue;
    }
    if (c == ' ' || c == '\t') {
      blank_before = true;
      continue;
    }
    if (c == '#' && blank_before) {
      comment = true;
      continue;
    }
    const bool value_start = before == '\n' || before == '[' || before == '{' || before == ',' ||
                             ((before == ':' || before == '-' || before == '?') && blank_before);
    if ((c == '"' || c == '\'') && value_start) {
      quote = c, open_line = line, open_column = column;
      continue;
    }
    before = c, blank_before = false;
  }
  return quote ? std::pair{open_line, open_column} : std::pair{0, 0};
}

}  // namespace

std::string ErrorMessage(const std::filesystem::path& file, int line, int column,
                         std::string_view field, std::string_view what) {
  std::ostringstream out;
  out << input::Printable(file.string(), 256) << ':' << line << ':' << column << ": "
      << (field.empty() ? std::string("document") : input::Printable(field, 128)) << ": "
      << OneLine(what);
  return out.str();
}

YamlNode::YamlNode(YAML::Node node, std::string field,
                   std::shared_ptr<const std::filesystem::path> file, YAML::Mark mark)
    : node_(std::move(node)), field_(std::move(field)), file_(std::move(file)), mark_(mark) {
  // an empty document or an absent value has no position of its own: 1:1 or the parent's
  if (mark_.is_null()) mark_ = YAML::Mark();
}

YamlNode YamlNode::Parse(const std::string& text, const std::filesystem::path& file_name) {
  auto file = std::make_shared<const std::filesystem::path>(file_name);
  try {
    // one document per file: a second one (after ---) would be silently ignored. Found in the
    // text: yaml-cpp 0.7's LoadAll loops for ever on a lone ',' (found by tests/fuzz)
    if (const int line = SecondDocumentLine(text); line > 0)
      throw SceneError(
          ErrorMessage(file_name, line, 1, "document", "a second YAML document; a file holds one"));
    if (const auto [line, column] = UnclosedQuote(text); line > 0)
      throw SceneError(ErrorMessage(file_name, line, column, "syntax",
                                    "a quote that is never closed (it would take in the rest of "
                                    "the file)"));
    const YAML::Node root = YAML::Load(text);
    return YamlNode(root, "", file, root.Mark());
  } catch (const YAML::ParserException& e) {
    // YAML syntax errors carry their own position
    throw SceneError(ErrorMessage(file_name, e.mark.line + 1, e.mark.column + 1, "syntax", e.msg));
  }
}

YamlNode YamlNode::Load(const std::filesystem::path& path) {
  // a regular file within the limit (never /dev/zero or a FIFO), else an error at 1:1
  std::string text;
  try {
    text = input::ReadBoundedFile(path, input::kMaxTextFileBytes);
  } catch (const input::InputError& e) {
    const std::string what = e.what();
    const std::string name = input::Printable(path.string(), 256) + ": ";
    throw SceneError(ErrorMessage(path, 1, 1, "file",
                                  what.rfind(name, 0) == 0 ? what.substr(name.size()) : what));
  }
  return Parse(text, path);
}

void YamlNode::Fail(std::string_view what) const {
  throw SceneError(ErrorMessage(*file_, Line(), Column(), field_, what));
}

std::string YamlNode::ChildField(std::string_view key) const {
  return field_.empty() ? std::string(key) : field_ + "." + std::string(key);
}

YamlNode YamlNode::Child(const YAML::Node& node, std::string field) const {
  const YAML::Mark mark = node.Mark().is_null() ? mark_ : node.Mark();
  return YamlNode(node, std::move(field), file_, mark);
}

std::string YamlNode::Describe() const {
  if (!node_.IsDefined() || node_.IsNull()) return "nothing";
  if (node_.IsMap()) return "a map";
  if (node_.IsSequence()) return "a list";
  const std::string tag = node_.Tag() == "?" || node_.Tag() == "!" ? "" : " tagged " + node_.Tag();
  return "'" + input::Printable(node_.Scalar()) + "'" + tag;
}

bool YamlNode::Has(std::string_view key) const {
  return node_.IsMap() && node_[std::string(key)].IsDefined();
}

void YamlNode::AllowKeys(std::initializer_list<std::string_view> allowed) const {
  AllowKeys(std::vector<std::string_view>(allowed));
}

void YamlNode::AllowKeys(const std::vector<std::string_view>& allowed) const {
  if (!node_.IsMap()) Fail("expected a map, got " + Describe());
  std::set<std::string> seen;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const YamlNode key = Child(it->first, ChildField(it->first.Scalar()));
    // every key must be known, and given once
    if (std::find(allowed.begin(), allowed.end(), it->first.Scalar()) == allowed.end())
      key.Fail("unknown key (expected " + JoinChoices(allowed) + ")");
    if (!seen.insert(it->first.Scalar()).second) key.Fail("duplicate key");
  }
}

YamlNode YamlNode::Required(std::string_view key) const {
  if (!node_.IsMap()) Fail("expected a map, got " + Describe());
  const YAML::Node child = node_[std::string(key)];
  // a missing field is reported where its map starts
  if (!child.IsDefined())
    YamlNode(node_, ChildField(key), file_, mark_).Fail("missing required field");
  return Child(child, ChildField(key));
}

std::optional<YamlNode> YamlNode::Optional(std::string_view key) const {
  if (!Has(key)) return std::nullopt;
  return Required(key);
}

std::vector<YamlNode> YamlNode::Items() const {
  if (!node_.IsSequence()) Fail("expected a list, got " + Describe());
  std::vector<YamlNode> items;
  for (std::size_t i = 0; i < node_.size(); ++i)
    items.push_back(Child(node_[i], field_ + "[" + std::to_string(i) + "]"));
  return items;
}

std::vector<std::pair<std::string, YamlNode>> YamlNode::Entries() const {
  if (!node_.IsMap()) Fail("expected a map, got " + Describe());
  std::vector<std::pair<std::string, YamlNode>> entries;
  for (auto it = node_.begin(); it != node_.end(); ++it)
    entries.emplace_back(it->first.Scalar(), Child(it->second, ChildField(it->first.Scalar())));
  return entries;
}

std::vector<YamlNode> YamlNode::Keys() const {
  if (!node_.IsMap()) Fail("expected a map, got " + Describe());
  std::vector<YamlNode> keys;
  for (auto it = node_.begin(); it != node_.end(); ++it)
    keys.push_back(Child(it->first, ChildField(it->first.Scalar())));
  return keys;
}

void YamlNode::CheckBounds(double value, const Bounds& bounds) const {
  const bool low = bounds.min_exclusive ? value <= bounds.min : value < bounds.min;
  if (!low && value <= bounds.max) return;
  // name the range the way a user thinks of it
  const std::string got = ", got " + FormatNumber(value);
  if (std::isinf(bounds.max) && bounds.min_exclusive)
    Fail("must be > " + FormatNumber(bounds.min) + got);
  if (std::isinf(bounds.max)) Fail("must be >= " + FormatNumber(bounds.min) + got);
  if (std::isinf(bounds.min)) Fail("must be <= " + FormatNumber(bounds.max) + got);
  if (bounds.min_exclusive)
    Fail("must be > " + FormatNumber(bounds.min) + " and <= " + FormatNumber(bounds.max) + got);
  Fail("must be between " + FormatNumber(bounds.min) + " and " + FormatNumber(bounds.max) + got);
}

double YamlNode::AsDouble(const Bounds& bounds) const {
  double value = 0;
  const input::NumberText scanned = IsPlainScalar(node_) ? input::ScanDouble(node_.Scalar(), value)
                                                         : input::NumberText::kNotANumber;
  if (scanned == input::NumberText::kOutOfRange) Fail("a number beyond any sensible range");
  if (scanned != input::NumberText::kOk) Fail("expected a number, got " + Describe());
  CheckBounds(value, bounds);
  return value;
}

int YamlNode::AsInt(const Bounds& bounds) const {
  int value = 0;
  const std::string text = IsPlainScalar(node_) ? node_.Scalar() : std::string();
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size())
    Fail("expected a whole number, got " + Describe());
  CheckBounds(value, bounds);
  return value;
}

bool YamlNode::AsBool() const {
  const std::string text = IsPlainScalar(node_) ? node_.Scalar() : std::string();
  if (text == "true" || text == "True" || text == "TRUE") return true;
  if (text == "false" || text == "False" || text == "FALSE") return false;
  Fail("expected true or false, got " + Describe());
}

std::string YamlNode::AsString() const {
  if (!node_.IsScalar()) Fail("expected a text, got " + Describe());
  // a file name, a scene name: the C library would cut it at a NUL ("\0"), so none is read
  if (node_.Scalar().find('\0') != std::string::npos) Fail("a text with a NUL byte (\\0)");
  return node_.Scalar();
}

std::string YamlNode::AsChoice(std::initializer_list<std::string_view> choices) const {
  const std::string value = AsString();
  if (std::find(choices.begin(), choices.end(), value) == choices.end())
    Fail("unknown value '" + value + "' (expected " + JoinChoices(choices) + ")");
  return value;
}

std::vector<double> YamlNode::AsDoubles(std::size_t min_count, std::size_t max_count,
                                        const Bounds& bounds) const {
  // the count first, so "[1, 2]" for a 3-vector says what is wrong with the list
  const std::string expected = min_count == max_count
                                   ? std::to_string(min_count)
                                   : std::to_string(min_count) + " to " + std::to_string(max_count);
  if (!node_.IsSequence()) Fail("expected a list of " + expected + " numbers, got " + Describe());
  if (node_.size() < min_count || node_.size() > max_count)
    Fail("expected a list of " + expected + " numbers, got " + std::to_string(node_.size()));
  std::vector<double> values;
  for (const YamlNode& item : Items()) values.push_back(item.AsDouble(bounds));
  return values;
}

Eigen::Vector2d YamlNode::AsVector2(const Bounds& bounds) const {
  const std::vector<double> v = AsDoubles(2, 2, bounds);
  return {v[0], v[1]};
}

Eigen::Vector3d YamlNode::AsVector3(const Bounds& bounds) const {
  const std::vector<double> v = AsDoubles(3, 3, bounds);
  return {v[0], v[1], v[2]};
}

double YamlNode::Double(std::string_view key, double fallback, const Bounds& bounds) const {
  const std::optional<YamlNode> child = Optional(key);
  return child ? child->AsDouble(bounds) : fallback;
}

int YamlNode::Int(std::string_view key, int fallback, const Bounds& bounds) const {
  const std::optional<YamlNode> child = Optional(key);
  return child ? child->AsInt(bounds) : fallback;
}

bool YamlNode::Bool(std::string_view key, bool fallback) const {
  const std::optional<YamlNode> child = Optional(key);
  return child ? child->AsBool() : fallback;
}

std::string YamlNode::String(std::string_view key, const std::string& fallback) const {
  const std::optional<YamlNode> child = Optional(key);
  return child ? child->AsString() : fallback;
}

}  // namespace vwc::scenes
