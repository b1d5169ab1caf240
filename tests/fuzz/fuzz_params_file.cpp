// libFuzzer target: the pipeline parameters file (eval/params_file.h: `--params FILE`, what
// `vwc tune` writes) on any bytes. Every input must parse or end in a SceneError; what parses
// must be written back (PipelineParamsYaml) to a file that reads back to the same text.
#include <cstddef>
#include <cstdint>
#include <string>

#include "eval/params_file.h"
#include "scenes/scene_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  vwc::core::PipelineParams params;
  try {
    params = vwc::eval::ParsePipelineParams(text, "fuzz.yaml");
  } catch (const vwc::scenes::SceneError&) {
    return 0;
  }
  // the file `vwc tune` would write of it reads back, to the same file
  const std::string written = vwc::eval::PipelineParamsYaml(params, "# fuzz\n");
  const std::string again = vwc::eval::PipelineParamsYaml(
      vwc::eval::ParsePipelineParams(written, "written.yaml"), "# fuzz\n");
  if (again != written) __builtin_trap();
  return 0;
}
