// libFuzzer target: the checked JSON reader (eval/json_file.h) and the baseline file on it
// (eval/baseline.h), the shapes frames.json, reports and baselines are read through.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "eval/baseline.h"
#include "eval/json_file.h"
#include "scenes/input_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const nlohmann::json j(vwc::eval::ParseJsonText(text, "fuzz.json"));
    vwc::eval::BaselineFromJson(j, "fuzz.json", text);  // with the text: the field locator too
  } catch (const vwc::scenes::InputError&) {
  }
  return 0;
}
