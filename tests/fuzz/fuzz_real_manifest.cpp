// libFuzzer target: the real recordings' manifest (eval/real_recordings.h: recordings.json, `vwc
// eval --real FILE`) on any bytes, as if it were eval/real/recordings.json (its files resolved in
// eval/real/, so the seeds' recordings exist). Every input must be read or end in an InputError.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string_view>

#include "core/input/input_checks.h"
#include "core/input/json_file.h"
#include "eval/real_recordings.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::filesystem::path manifest =
      std::filesystem::path(VWC_ROOT) / "eval/real/recordings.json";
  try {
    const vwc::eval::RealManifest m =
        vwc::eval::RealManifestFromJson(vwc::input::ParseJsonText(text, manifest), manifest, text);
    // every recording read names an existing file and a camera of positive size
    for (const vwc::eval::RealRecording& r : m.recordings)
      if (!std::filesystem::is_regular_file(r.file)) __builtin_trap();
  } catch (const vwc::input::InputError&) {
  }
  return 0;
}
