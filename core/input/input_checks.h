// The one place for checking untrusted input outside the YAML reader: bounded file reads, numbers
// parsed with the name of their field, and text made safe to print. core/input/ is the lowest
// room of the house (the standard library, and nlohmann's JSON for json_file.h): every reader of
// files (scenes, renderer, eval, sim/io) uses it, and it uses nothing of theirs. The limits are in
// core/input/input_limits.h. Every failure is an InputError whose what() is the one line a user
// sees:
//   FILE: field: what is wrong       (or "--option: what is wrong" for the command line)
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace vwc::input {

// Bad input: a file, a field or an option that cannot be used. what() names it.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "FILE: field: what" on one line, the field and what made printable (no raw bytes).
std::string FieldMessage(const std::filesystem::path& file, std::string_view field,
                         std::string_view what);

// What `path` is when it is not a regular file ("a folder", "a character device", "a FIFO", ...,
// "no such file", or the system's reason it cannot be looked up: "too many levels of symbolic
// links"); "" for a regular file.
std::string NotARegularFile(const std::filesystem::path& path);

// The whole of a regular file of at most `max_bytes`; a device, a FIFO, a folder or a larger file
// is refused before it is read. Throws InputError "FILE: what is wrong".
std::string ReadBoundedFile(const std::filesystem::path& path, std::uintmax_t max_bytes);

// Text as it may be echoed in a message: control bytes and invalid UTF-8 become \xNN, and text
// longer than `max_chars` is cut with "...".
std::string Printable(std::string_view text, std::size_t max_chars = 64);

// A name or path from the input as a message or a progress line quotes it (a scene, a folder, a
// recording, a file): Printable, up to 256 characters.
inline std::string Shown(std::string_view text) { return Printable(text, 256); }

// A number in a message: %g, never 309 digits.
std::string ShortNumber(double v);

// How a text reads as a number: a finite double, not a number at all, or beyond a double's range.
enum class NumberText { kOk, kNotANumber, kOutOfRange };
// The text as a double (optional leading '+', from_chars syntax otherwise); denormals (4e-320)
// are numbers, and read as the tiny values they are.
NumberText ScanDouble(std::string_view text, double& value);

// A finite number written in full ("1.5", "-2e-3"; no hex, no inf/nan, no trailing text), whose
// magnitude is at most `max_abs`. Throws InputError "FIELD: 'TEXT' is not a number" or
// "FIELD: TEXT is out of range".
double ParseDouble(std::string_view text, std::string_view field, double max_abs = 1e300);
// A whole number in [min, max]. Throws InputError naming the field.
std::int64_t ParseInteger(std::string_view text, std::string_view field, std::int64_t min,
                          std::int64_t max);
// A non-negative whole number (a seed): "-1" is refused, not wrapped. Throws InputError.
std::uint64_t ParseUnsigned(std::string_view text, std::string_view field);
// A run of whole numbers first .. first + count - 1 (seeds, trials).
struct WholeRange {
  std::uint64_t first = 0;
  std::uint64_t count = 0;
};
// "a-b" or "a": whole numbers 0 <= a <= b (digits only: "-1" and "-3--2" are refused, not
// wrapped) with b - a < max_count. Throws InputError "FIELD: expected a-b ..., got 'TEXT'".
WholeRange ParseRange(std::string_view text, std::string_view field, std::uint64_t max_count);
// Why seeds first .. first + count - 1 do not exist, or "": count >= 1 and the last one within
// 2^64 - 1 (seed 18446744073709551615 and 2 seeds would wrap to seed 0).
std::string SeedSpanProblem(std::uint64_t first, std::int64_t count);

// "a,b,c": each a number (ParseDouble); `counts` lists the accepted list lengths.
std::vector<double> ParseDoubleList(std::string_view text, std::string_view field,
                                    const std::vector<std::size_t>& counts);

struct ImageSize {
  int width_px = 0;
  int height_px = 0;
};
// "WxH", each side a whole number in [1, kMaxImageSidePx]. Throws InputError naming the field.
ImageSize ParseImageSize(std::string_view text, std::string_view field);

// Why `name` cannot be a part of an output file name ("" when it can): a non-empty text of at
// most `max_chars` of [A-Za-z0-9._-], not starting with '.' (so never "." or ".."). Scene and
// recording names (kMaxNameChars) and the components of a path in a report (kMaxFileNameChars).
std::string FileNameProblem(std::string_view name, std::size_t max_chars);
// Why `path` cannot be a file inside the folder it is read from ("" when it can): relative, its
// components separated by single '/', each passing FileNameProblem (no "..", no absolute path).
std::string RelativePathProblem(std::string_view path);

// Why an image of width x height pixels is more than the pipeline takes ("" when it is not): more
// than kMaxSensorSidePx a side or kMaxSensorPixels in all, or, for an unorganized cloud of
// `points` points (given), more than max(kMinImagePixels, kMaxPixelsPerPoint * points).
std::string ImageSizeProblem(std::int64_t width_px, std::int64_t height_px,
                             std::optional<std::size_t> points = std::nullopt);

// The deepest nesting of [ and { in JSON text (strings skipped); used to refuse a document
// before a recursive parser sees it.
int JsonDepth(std::string_view text);

}  // namespace vwc::input
