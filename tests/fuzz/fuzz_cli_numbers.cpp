// libFuzzer target: the command line's number and list parsers (core/input/input_checks.h) and the
// camera and gravity checks they feed (core/intrinsics.h), as --intrinsics, --gravity, --size,
// --seed and --seconds use them.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/input/input_checks.h"
#include "core/intrinsics.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  using namespace vwc;
  auto attempt = [](auto&& f) {
    try {
      f();
    } catch (const input::InputError&) {
    }
  };
  attempt([&] { input::ParseDouble(text, "--x"); });
  attempt([&] { input::ParseUnsigned(text, "--seed"); });
  attempt([&] { input::ParseInteger(text, "--frames", 1, 1'000'000); });
  attempt([&] { input::ParseImageSize(text, "--size"); });
  attempt([&] {
    const std::vector<double> v = input::ParseDoubleList(text, "--intrinsics", {4, 9});
    core::Intrinsics K;
    K.fx_px = v[0], K.fy_px = v[1], K.cx_px = v[2], K.cy_px = v[3];
    core::IntrinsicsProblem(K);
  });
  attempt([&] {
    const std::vector<double> g = input::ParseDoubleList(text, "--gravity", {3});
    core::GravityProblem(Eigen::Vector3d(g[0], g[1], g[2]));
  });
  input::Printable(text);
  input::JsonDepth(text);
  return 0;
}
