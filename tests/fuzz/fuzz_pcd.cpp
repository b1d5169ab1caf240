// libFuzzer target: the PCD header checks and PCL's reader behind them (sim/io/pcd_reader.h), and
// the 16-bit depth PNG decoder (eval/depth_png.h). The first byte picks the reader (even: PCD, odd:
// PNG); the rest is the file (a PCD goes through a file, as PCL reads only files).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "eval/depth_png.h"
#include "sim/io/pcd_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    if (data[0] % 2) {
      vwc::eval::DecodeGray16Png(bytes, "fuzz.png");
      return 0;
    }
    // one file per process, removed at its exit
    static const struct TempFile {
      std::filesystem::path path = std::filesystem::temp_directory_path() /
                                   ("vwc_fuzz_" + std::to_string(::getpid()) + ".pcd");
      ~TempFile() {
        std::error_code ec;
        std::filesystem::remove(path, ec);
      }
    } temp;
    const std::filesystem::path& file = temp.path;
    std::ofstream(file, std::ios::binary | std::ios::trunc).write(bytes.data(), bytes.size());
    const vwc::sim::PcdData pcd = vwc::sim::ReadPcd(file);
    // every column holds one value per point
    for (const auto& [name, column] : pcd.columns)
      if (column.size() != pcd.points) __builtin_trap();
  } catch (const vwc::input::InputError&) {
  }
  return 0;
}
