// Prints core::DetectHazard's result and floor profile bit for bit (hex floats) on the rendered
// frames of library scenes with drops, stairs and clutter, for every method (issue 24: the
// shipped build's AVX2 clones must agree with the generic code). Built twice: linked with
// core/hazard.cpp as the release compiles it (target_clones, AVX2 chosen on a CPU that has it)
// and with a copy compiled without the clones (VWC_NO_AVX2_CLONES). HazardClones.AgreeBitForBit
// (hazard_clones_test.cpp) runs both and compares their output.
#include <cstdio>
#include <string>
#include <vector>

#include "core/hazard.h"
#include "core/pipeline.h"
#include "eval/runner.h"
#include "renderer/sensor_profile.h"
#include "renderer/simulator.h"
#include "scenes/scene_file.h"

namespace {

using namespace vwc;

void PrintNumbers(const char* name, const std::vector<double>& x) {
  std::printf(" %s", name);
  for (double v : x) std::printf(" %a", v);
}

// One frame's hazard and profile, every number exact.
void Print(const core::Hazard& h, const core::FloorProfile& p) {
  std::printf("kind %d d %a bearing %a conf %a drop %a at %a %a %a", static_cast<int>(h.kind),
              h.distance_m, h.bearing_deg, h.confidence, h.drop_m, h.position_gl.x(),
              h.position_gl.y(), h.position_gl.z());
  PrintNumbers("expected", p.expected);
  PrintNumbers("floor", p.floor);
  PrintNumbers("below", p.below);
  PrintNumbers("above", p.above);
  std::printf("\n");
}

}  // namespace

int main() {
  const std::vector<core::Method> methods = {
      core::MethodNamed("combined"), core::MethodNamed("vdisparity"), core::MethodNamed("ransac"),
      core::MethodNamed("adaptive")};
  int hazards = 0;
  for (const char* name : {"kerb_drop", "stairs_down", "corridor_hole", "office_clutter"}) {
    const scenes::Scene scene = scenes::LoadScene(name);
    const renderer::SensorProfile profile = renderer::LoadSensorProfile(scene, "");
    renderer::Simulator sim(scene, profile, {1, true, 0.2});
    for (core::Method m : methods) {
      core::PipelineParams params;
      params.ground.method = m;
      params.ground.line = eval::LineSearchFor(profile, params.ground.line);
      core::MethodState tracker;  // what the method carries between frames
      // every third frame of the walk, the ground found as the device finds it
      for (int i = 0; i < sim.FrameCount(); i += 3) {
        const core::SensorFrame frame = sim.Frame(i).frame;
        const core::FrameResult r = core::RunPipeline(frame, params, &tracker);
        core::FloorProfile p;
        const core::Hazard h = core::DetectHazard(frame, r.ground, params.hazard, &p);
        hazards += h.Present();
        std::printf("%s %s %d ", name, std::string(core::MethodName(m)).c_str(), i);
        Print(h, p);
      }
    }
  }
  std::printf("hazards %d\n", hazards);
  return 0;
}
