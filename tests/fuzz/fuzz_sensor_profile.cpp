// libFuzzer target: the sensor profile reader (renderer/sensor_profile.h, `--sensor FILE` and a
// scene's `sensor:`) on any bytes, through a file as the commands read it. Every input must load
// or end in a SceneError; a crash, a hang, a leak or undefined behaviour is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "renderer/sensor_profile.h"
#include "scenes/scene_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // one file per process, removed at its exit
  static const struct TempFile {
    std::filesystem::path path = std::filesystem::temp_directory_path() /
                                 ("vwc_fuzz_profile_" + std::to_string(::getpid()) + ".yaml");
    ~TempFile() {
      std::error_code ec;
      std::filesystem::remove(path, ec);
    }
  } temp;
  std::ofstream(temp.path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  try {
    const vwc::renderer::SensorProfile profile = vwc::renderer::LoadSensorProfile(temp.path);
    // what the reader lets through is a camera the renderer can take: a positive image size
    if (profile.intrinsics.width_px < 1 || profile.intrinsics.height_px < 1) __builtin_trap();
  } catch (const vwc::scenes::SceneError&) {
  }
  return 0;
}
