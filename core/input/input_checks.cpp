#include "core/input/input_checks.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>

#include "core/input/input_limits.h"

namespace vwc::input {

namespace {

[[noreturn]] void Fail(std::string_view field, const std::string& what) {
  throw InputError(std::string(field) + ": " + what);
}

// The length of the valid UTF-8 sequence at `s[i]`, 0 if there is none.
std::size_t Utf8Length(std::string_view s, std::size_t i) {
  const auto c = static_cast<unsigned char>(s[i]);
  const std::size_t n = c >= 0xF0 && c <= 0xF4 ? 4 : c >= 0xE0 ? 3 : c >= 0xC2 && c < 0xE0 ? 2 : 0;
  if (n == 0 || i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k)
    if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return 0;
  return n;
}

}  // namespace

std::string ShortNumber(double v) {
  char s[32];
  std::snprintf(s, sizeof(s), "%g", v);
  return s;
}

std::string FieldMessage(const std::filesystem::path& file, std::string_view field,
                         std::string_view what) {
  return Printable(file.string(), 256) + ": " + Printable(field, 128) + ": " + Printable(what, 512);
}

std::string NotARegularFile(const std::filesystem::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    // the system's reason in lower case ("too many levels of symbolic links")
    if (errno == ENOENT || errno == ENOTDIR) return "no such file";
    std::string why = std::strerror(errno);
    if (!why.empty()) why[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(why[0])));
    return why;
  }
  if (S_ISREG(st.st_mode)) return "";
  if (S_ISDIR(st.st_mode)) return "a folder";
  if (S_ISCHR(st.st_mode)) return "a character device";
  if (S_ISBLK(st.st_mode)) return "a block device";
  if (S_ISFIFO(st.st_mode)) return "a FIFO";
  if (S_ISSOCK(st.st_mode)) return "a socket";
  return "not a regular file";
}

std::string ReadBoundedFile(const std::filesystem::path& path, std::uintmax_t max_bytes) {
  const std::string name = Printable(path.string(), 256);
  // a regular file of a known size: never a device, a FIFO or a folder (they may never end)
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError(name + ": " + NotARegularFile(path));
  if (!S_ISREG(st.st_mode)) throw InputError(name + ": not a regular file");
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes)
    throw InputError(name + ": " + std::to_string(st.st_size) + " bytes, more than the limit of " +
                     std::to_string(max_bytes));
  // then at most that many bytes (the file may grow while it is read)
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(name + ": cannot be opened for reading");
  std::string text(static_cast<std::size_t>(st.st_size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  return text;
}

std::string Printable(std::string_view text, std::size_t max_chars) {
  std::string out;
  std::size_t shown = 0;
  for (std::size_t i = 0; i < text.size(); ++shown) {
    if (shown == max_chars) return out + "...";
    const auto c = static_cast<unsigned char>(text[i]);
    // printable ASCII and whole UTF-8 characters as they are, every other byte as \xNN
    const std::size_t n = c >= 0x20 && c < 0x7F ? 1 : c >= 0x80 ? Utf8Length(text, i) : 0;
    if (n > 0) {
      out.append(text.substr(i, n));
      i += n;
      continue;
    }
    char hex[8];
    std::snprintf(hex, sizeof(hex), "\\x%02X", c);
    out += hex;
    ++i;
  }
  return out;
}

NumberText ScanDouble(std::string_view text, double& value) {
  // from_chars's syntax, with an optional '+'; no spaces, no hex, no inf or nan
  if (text.size() > 1 && text[0] == '+' && text[1] != '-') text.remove_prefix(1);
  if (text.empty() || text.size() > 400) return NumberText::kNotANumber;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value, std::chars_format::general);
  if (ptr != end) return NumberText::kNotANumber;
  if (ec == std::errc::result_out_of_range) {
    // too large, or a denormal from_chars does not return: strtod tells them apart
    const std::string copy(text);
    errno = 0;
    value = std::strtod(copy.c_str(), nullptr);
    return std::isfinite(value) ? NumberText::kOk : NumberText::kOutOfRange;
  }
  if (ec != std::errc() || !std::isfinite(value)) return NumberText::kNotANumber;
  return NumberText::kOk;
}

double ParseDouble(std::string_view text, std::string_view field, double max_abs) {
  double value = 0;
  const NumberText scanned = ScanDouble(text, value);
  if (scanned == NumberText::kNotANumber) Fail(field, "'" + Printable(text) + "' is not a number");
  if (scanned == NumberText::kOutOfRange || std::abs(value) > max_abs)
    Fail(field, Printable(text, 24) + " is out of range (at most " + ShortNumber(max_abs) +
                    " in magnitude)");
  return value;
}

std::int64_t ParseInteger(std::string_view text, std::string_view field, std::int64_t min,
                          std::int64_t max) {
  if (!text.empty() && text[0] == '+') text.remove_prefix(1);
  std::int64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ptr != end || (ec != std::errc() && ec != std::errc::result_out_of_range))
    Fail(field, "'" + Printable(text) + "' is not a whole number");
  if (ec == std::errc::result_out_of_range || value < min || value > max)
    Fail(field, "must be between " + std::to_string(min) + " and " + std::to_string(max) +
                    ", got " + Printable(text, 24));
  return value;
}

std::uint64_t ParseUnsigned(std::string_view text, std::string_view field) {
  if (!text.empty() && text[0] == '+') text.remove_prefix(1);
  std::uint64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  // from_chars of an unsigned type refuses a '-': no wrap-around to 2^64 - 1
  if (text.empty() || ptr != end || (ec != std::errc() && ec != std::errc::result_out_of_range))
    Fail(field, "'" + Printable(text) + "' is not a whole number >= 0");
  if (ec == std::errc::result_out_of_range)
    Fail(field, "must be at most 18446744073709551615, got " + Printable(text, 24));
  return value;
}

namespace {

// Digits only, within 64 bits.
bool WholeNumber(std::string_view text, std::uint64_t& value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return !text.empty() && ptr == end && ec == std::errc();
}

}  // namespace

WholeRange ParseRange(std::string_view text, std::string_view field, std::uint64_t max_count) {
  // "a" or "a-b", split at the first '-'
  const std::size_t dash = text.find('-');
  const std::string_view a_text = text.substr(0, dash);
  const std::string_view b_text = dash == std::string_view::npos ? a_text : text.substr(dash + 1);
  std::uint64_t a = 0, b = 0;
  if (!WholeNumber(a_text, a) || !WholeNumber(b_text, b) || b < a || b - a >= max_count)
    Fail(field, "expected a-b, whole numbers with 0 <= a <= b < a + " + std::to_string(max_count) +
                    ", got '" + Printable(text, 48) + "'");
  return {a, b - a + 1};
}

std::string SeedSpanProblem(std::uint64_t first, std::int64_t count) {
  if (count < 1) return "at least one seed";
  const std::uint64_t max = std::numeric_limits<std::uint64_t>::max();
  if (static_cast<std::uint64_t>(count - 1) > max - first)
    return "seed " + std::to_string(first) + " and " + std::to_string(count) +
           " seeds go past the last seed, " + std::to_string(max);
  return "";
}

std::vector<double> ParseDoubleList(std::string_view text, std::string_view field,
                                    const std::vector<std::size_t>& counts) {
  std::vector<double> values;
  // each item between commas, an empty one included ("1,,2" is an error, not two numbers)
  for (std::size_t start = 0; values.size() <= 64;) {
    const std::size_t comma = text.find(',', start);
    const std::string_view item = text.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    values.push_back(ParseDouble(item, field));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  for (std::size_t n : counts)
    if (values.size() == n) return values;
  std::string expected;
  for (std::size_t i = 0; i < counts.size(); ++i)
    expected += (i ? " or " : "") + std::to_string(counts[i]);
  Fail(field, "expected " + expected + " comma-separated numbers, got " +
                  (values.size() > 64 ? std::string("more") : std::to_string(values.size())));
}

ImageSize ParseImageSize(std::string_view text, std::string_view field) {
  const std::size_t x = text.find('x');
  if (x == std::string_view::npos || x == 0 || x + 1 == text.size())
    Fail(field, "expected WxH, e.g. 224x172, got '" + Printable(text) + "'");
  ImageSize size;
  size.width_px = static_cast<int>(ParseInteger(text.substr(0, x), field, 1, kMaxImageSidePx));
  size.height_px = static_cast<int>(ParseInteger(text.substr(x + 1), field, 1, kMaxImageSidePx));
  return size;
}

int JsonDepth(std::string_view text) {
  int depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (in_string) {
      // inside a string only its end counts (an escaped quote does not end it)
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    if (c == '[' || c == '{') deepest = std::max(deepest, ++depth);
    if (c == ']' || c == '}') --depth;
  }
  return deepest;
}

std::string FileNameProblem(std::string_view name, std::size_t max_chars) {
  if (name.empty()) return "must not be empty";
  if (name.size() > max_chars)
    return std::to_string(name.size()) + " characters, more than " + std::to_string(max_chars);
  // only letters, digits and . _ - : no folder separator, no control or shell character
  const auto allowed = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
           c == '_' || c == '-';
  };
  if (!std::all_of(name.begin(), name.end(), allowed))
    return "'" + Printable(name) + "' has characters other than A-Z a-z 0-9 . _ -";
  // never hidden, never "." or ".."
  if (name.front() == '.') return "'" + Printable(name) + "' starts with '.'";
  return "";
}

std::string RelativePathProblem(std::string_view path) {
  if (path.empty()) return "must not be empty";
  if (path.front() == '/')
    return "'" + Printable(path, 256) + "' is absolute, not inside the folder";
  // each component a plain file name
  for (std::size_t start = 0; start <= path.size();) {
    const std::size_t end = std::min(path.find('/', start), path.size());
    const std::string why = FileNameProblem(path.substr(start, end - start), kMaxFileNameChars);
    if (!why.empty())
      return "'" + Printable(path, 256) + "' is not a path inside the folder: " + why;
    start = end + 1;
  }
  return "";
}

std::string ImageSizeProblem(std::int64_t width_px, std::int64_t height_px,
                             std::optional<std::size_t> points) {
  const std::string size = std::to_string(width_px) + "x" + std::to_string(height_px);
  if (width_px < 1 || height_px < 1 || width_px > kMaxSensorSidePx || height_px > kMaxSensorSidePx)
    return "an image of " + size + " pixels; the limit is 1 to " +
           std::to_string(kMaxSensorSidePx) + " a side";
  // the pixels in all, which the pipeline holds several times over
  const auto pixels = static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px);
  if (pixels > kMaxSensorPixels)
    return "an image of " + size + " pixels; the limit is " + std::to_string(kMaxSensorPixels) +
           " pixels";
  // an unorganized cloud cannot fill more than a bounded image
  if (points && pixels > std::max(kMinImagePixels, kMaxPixelsPerPoint * *points))
    return "an image of " + size + " pixels for a cloud of " + std::to_string(*points) +
           " points; the limit is " + std::to_string(kMaxPixelsPerPoint) +
           " pixels per point (or " + std::to_string(kMinImagePixels) + ")";
  return "";
}

}  // namespace vwc::input
