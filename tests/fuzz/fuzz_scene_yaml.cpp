// libFuzzer target: the scene YAML reader (scenes/scene_file.h) on any bytes. Every input must
// parse or end in a SceneError; a crash, a leak or undefined behaviour is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "scenes/scene_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    vwc::scenes::ParseScene(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
  } catch (const vwc::scenes::SceneError&) {
  }
  return 0;
}
