// libFuzzer target: the checked JSON reader (core/input/json_file.h) and the baseline file on it
// (eval/baseline.h), the shapes frames.json, reports and baselines are read through.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/input/input_checks.h"
#include "core/input/json_file.h"
#include "eval/baseline.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const nlohmann::json j(vwc::input::ParseJsonText(text, "fuzz.json"));
    vwc::eval::BaselineFromJson(j, "fuzz.json", text);  // with the text: the field locator too
  } catch (const vwc::input::InputError&) {
  }
  return 0;
}
