// `vwc sim` end to end, headless under Xvfb (CTest runs this binary through xvfb-run; without a
// display or an OpenGL 3.3 context the window fails to open and these tests fail, never skip):
// the panels on the screenshot, a scripted walk, a recorded walk replayed, a scripted parameter.
#include <gtest/gtest.h>
#include <png.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/pipeline.h"
#include "eval/runner.h"
#include "renderer/sensor_profile.h"
#include "renderer/simulator.h"
#include "scenes/scene_file.h"
#include "sim/audio/audio_sink.h"
#include "sim/engine/engine.h"
#include "sim/io/frame_source.h"
#include "tests/sim/vwc_process.h"

namespace vwc::sim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The live radar plays on OpenAL Soft's null backend: a playback device to OpenAL (its mixer
// thread runs, HRTF and all) that needs no sound card, so the engine's live audio opens, and its
// test fails without it, on any machine; set before OpenAL's first call reads it.
[[maybe_unused]] const bool kNullAudioBackend = ::setenv("ALSOFT_DRIVERS", "null", 1) == 0;

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
  const std::uint8_t* At(int x, int y) const {
    return &rgb[(static_cast<std::size_t>(y) * width + x) * 3];
  }
};

Image ReadPng(const fs::path& file) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  Image image;
  if (!png_image_begin_read_from_file(&png, file.c_str())) return image;
  png.format = PNG_FORMAT_RGB;
  image.width = static_cast<int>(png.width), image.height = static_cast<int>(png.height);
  image.rgb.resize(PNG_IMAGE_SIZE(png));
  png_image_finish_read(&png, nullptr, image.rgb.data(), 0, nullptr);
  return image;
}

bool IsGreen(const std::uint8_t* p) { return p[1] > 120 && p[0] < 90 && p[2] < 90; }
bool IsRed(const std::uint8_t* p) { return p[0] > 170 && p[1] < 80 && p[2] < 80; }

// A headless run: its state JSON (and the screenshot beside it).
json Sim(const fs::path& dir, const std::string& args, const std::string& script = "") {
  std::string options = args + " --state " + (dir / "state.json").string() + " --screenshot " +
                        (dir / "shot.png").string();
  if (!script.empty()) {
    std::ofstream(dir / "script.txt") << script;
    options += " --script " + (dir / "script.txt").string();
  }
  const Result r = RunVwc("sim " + options);
  EXPECT_EQ(r.status, 0) << r.output;
  return json::parse(ReadAll(dir / "state.json"));
}

TEST(SimWindow, DrawsEveryPanelWithFloorAndObstacles) {
  const fs::path dir = TempDir("sim_panels");
  const json state = Sim(dir, "office_clutter --seconds 2");
  const Image shot = ReadPng(dir / "shot.png");
  // the default size (vwc sim --size)
  ASSERT_EQ(shot.width, 1600);
  ASSERT_EQ(shot.height, 900);
  // every panel of issue 12 drawn: its rectangle holds more than one colour
  for (const char* name :
       {"World", "Device view", "v-disparity", "Polar histogram", "Map", "Timeline", "Controls"}) {
    ASSERT_TRUE(state["panels"].contains(name)) << name;
    const json r = state["panels"][name];
    std::set<int> colours;
    for (int y = r[1].get<int>() + 30; y < r[1].get<int>() + r[3].get<int>() - 2; y += 7)
      for (int x = r[0].get<int>() + 2; x < r[0].get<int>() + r[2].get<int>() - 2; x += 7) {
        const std::uint8_t* p = shot.At(x, y);
        colours.insert(p[0] << 16 | p[1] << 8 | p[2]);
      }
    EXPECT_GT(colours.size(), 8u) << name << " looks empty";  // text, plots: a blank panel has 1-2
  }
  // the device view: floor green where the scene has floor (office_clutter starts on an open
  // floor, the pipeline labelled floor points)
  const int floor_points = state["timeline"].back()["floor_points"];
  ASSERT_GT(floor_points, 1000);  // a 172 x 224 image, half of it floor
  const json d = state["device_image"];
  int green = 0, pixels = 0;
  for (int y = d[1].get<int>(); y < d[3].get<int>(); ++y)
    for (int x = d[0].get<int>(); x < d[2].get<int>(); ++x)
      green += IsGreen(shot.At(x, y)), ++pixels;
  EXPECT_GT(green, pixels / 10) << "the labels view shows little floor green";
  // the polar plot: red where the CPH has an obstacle (mid-way between the obstacle and the rim),
  // dark where it has none
  const json polar = state["polar"][0];
  const double cx = polar["centre_x"], cy = polar["centre_y"], radius = polar["radius_px"];
  const double max_m = polar["max_m"], heading = state["heading_deg"];
  int obstacles = 0, red_where_obstacle = 0, free = 0, red_where_free = 0;
  for (int k = 0; k < 72; ++k) {
    const json cph = state["cph_m"][k];
    const double rel = (k * 5 + 2.5 - heading) * M_PI / 180;  // ahead up, clockwise
    const bool occupied = !cph.is_null() && cph.get<double>() < max_m - 0.3;
    const double r = occupied ? radius * (cph.get<double>() / max_m + 1) / 2 : radius * 0.55;
    const std::uint8_t* p =
        shot.At(static_cast<int>(cx + r * std::sin(rel)), static_cast<int>(cy - r * std::cos(rel)));
    if (occupied) ++obstacles, red_where_obstacle += IsRed(p);
    if (cph.is_null()) ++free, red_where_free += IsRed(p);
  }
  ASSERT_GE(obstacles, 3);  // office_clutter at 2 s: the desk and boxes ahead (5 sectors)
  EXPECT_GE(red_where_obstacle, obstacles * 8 / 10);  // range rings may cross a probe
  EXPECT_EQ(red_where_free, 0);
}

TEST(SimWindow, ScriptedWalkMovesTheUserByTheExpectedDistance) {
  const fs::path dir = TempDir("sim_walk");
  // W held for 2 s at the walk speed of 1 m/s (sim/window/window_main.cpp kWalkSpeedMS)
  const json state = Sim(dir, "empty_room --seconds 3", "0 walk on\n0 key W down\n2 key W up\n");
  const json& path = state["path_m"];
  ASSERT_EQ(path.size(), 15u);  // 3 s at 5 FPS
  const double dx = path.back()[0].get<double>() - path.front()[0].get<double>();
  const double dy = path.back()[1].get<double>() - path.front()[1].get<double>();
  EXPECT_NEAR(std::hypot(dx, dy), 2.0, 1e-5);  // 1 m/s x 2 s; float positions in the JSON
}

TEST(SimWindow, RecordedWalkReloadsAsASceneAndReplaysToTheSameFrames) {
  const fs::path dir = TempDir("sim_record");
  const fs::path walk = dir / "walk.yaml";
  // walk, turn and tilt through office_clutter, then record (before the 15th frame: 14 frames)
  const json state = Sim(dir, "office_clutter --seconds 3",
                         "0 walk on\n0 key W down\n0.6 key A down\n1.4 key A up\n1.4 key DOWN "
                         "down\n2 key DOWN up\n2.8 record " +
                             walk.string() + "\n");
  ASSERT_TRUE(fs::exists(walk)) << state["notice"];
  // the walk is a scene `vwc run` (and `vwc eval`) accept; its frames are the window's
  const Result run = RunVwc("run " + walk.string() + " --out " + (dir / "replay").string());
  ASSERT_EQ(run.status, 0) << run.output;
  const json replay = json::parse(ReadAll(dir / "replay" / "run.json"));
  ASSERT_EQ(replay["frames"].size(), 14u);
  for (std::size_t i = 0; i < 14; ++i) {
    EXPECT_EQ(replay["frames"][i]["floor_points"], state["timeline"][i]["floor_points"]) << i;
    EXPECT_EQ(replay["frames"][i]["obstacle_points"], state["timeline"][i]["obstacle_points"]) << i;
  }
  const Result eval =
      RunVwc("eval " + walk.string() + " --frames 4 --report " + (dir / "report").string());
  EXPECT_EQ(eval.status, 0) << eval.output;
}

TEST(SimWindow, ScriptedParameterChangesTheLabelsAsThePipelineAloneWould) {
  const fs::path dir = TempDir("sim_param");
  // the floor band narrowed from 7 cm (§3.2.2) to 2 cm at 1 s: from frame 5 on
  const json state =
      Sim(dir, "office_clutter --seconds 2", "1 set ground.classify.floor_band_m 0.02\n");
  // the same frames through the pipeline alone
  const scenes::Scene scene = scenes::LoadScene("office_clutter");
  const renderer::SensorProfile profile = renderer::LoadSensorProfile(scene.sensor);
  renderer::Simulator sim(scene, profile, {1, true, 0.2});
  core::PipelineParams params;
  params.ground.line = eval::LineSearchFor(profile, params.ground.line);
  core::PipelineParams narrow = params;
  narrow.ground.classify.floor_band_m = 0.02;
  core::MethodState tracker;                 // what the method carries between frames
  ASSERT_EQ(state["timeline"].size(), 10u);  // 2 s at 5 FPS
  int differs = 0;
  for (int i = 0; i < 10; ++i) {
    const renderer::SimFrame f = sim.Frame(i);
    const core::FrameResult wide = core::RunPipeline(f.frame, params);
    const core::FrameResult r = core::RunPipeline(f.frame, i < 5 ? params : narrow, &tracker);
    int floor = 0;
    for (core::PointLabel l : r.ground.labels) floor += l == core::PointLabel::kFloor;
    int floor_wide = 0;
    for (core::PointLabel l : wide.ground.labels) floor_wide += l == core::PointLabel::kFloor;
    EXPECT_EQ(state["timeline"][i]["floor_points"].get<int>(), floor) << i;
    differs += floor != floor_wide;
  }
  EXPECT_GE(differs, 4);  // the narrow band drops floor points in every frame after the change
}

TEST(SimWindow, SameScriptGivesTheSameFrames) {
  // headless runs step the device frame by frame: two runs of one script agree frame by frame
  const std::string script = "0 walk on\n0 key W down\n0.4 key D down\n1 key D up\n";
  const fs::path a = TempDir("sim_same_a"), b = TempDir("sim_same_b");
  const json first = Sim(a, "office_clutter --seconds 1.6", script);
  const json second = Sim(b, "office_clutter --seconds 1.6", script);
  ASSERT_EQ(first["timeline"].size(), 8u);  // 1.6 s at 5 FPS
  EXPECT_EQ(first["timeline"], second["timeline"]);
  EXPECT_EQ(first["path_m"], second["path_m"]);
}

TEST(SimWindow, BadScriptLineIsNamed) {
  const fs::path dir = TempDir("sim_bad_script");
  std::ofstream(dir / "bad.txt") << "0 walk on\n1 jump high\n";
  const Result r = RunVwc("sim empty_room --screenshot " + (dir / "x.png").string() + " --script " +
                          (dir / "bad.txt").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("bad.txt:2: jump: unknown command"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "x.png"));  // no half-written output
}

// The floor points of every frame of a folder through the pipeline alone, `params` from frame
// `from` on (the tracker carried over, as the window's device does).
std::vector<int> FloorPointsOfFolder(const fs::path& dir, const core::PipelineParams& params,
                                     const core::PipelineParams& changed, int from) {
  const std::unique_ptr<FrameSource> source = OpenFramesDir(dir);
  core::MethodState tracker;  // what the method carries between frames
  std::vector<int> floor;
  for (int i = 0; i < source->Count(); ++i) {
    const core::FrameResult r =
        core::RunPipeline(source->Frame(i).frame, i < from ? params : changed, &tracker);
    floor.push_back(0);
    for (core::PointLabel l : r.ground.labels) floor.back() += l == core::PointLabel::kFloor;
  }
  return floor;
}

TEST(SimWindow, PlaysARenderedFramesFolderAndReRunsThePipeline) {
  const fs::path dir = TempDir("sim_frames");
  const fs::path frames = dir / "frames";
  const Result render = RunVwc("render office_clutter --frames 6 --out " + frames.string());
  ASSERT_EQ(render.status, 0) << render.output;
  // the floor band narrowed from 7 cm (§3.2.2) to 2 cm at 0.6 s: from frame 3 on
  const json state = Sim(dir, "frames " + frames.string() + " --seconds 1.2",
                         "0.6 set ground.classify.floor_band_m 0.02\n0 walk on\n");
  ASSERT_EQ(state["timeline"].size(), 6u);  // 1.2 s at 5 FPS, the folder's 6 frames
  // the same frames through the pipeline alone, with the parameters `vwc run DIR` uses
  const std::unique_ptr<FrameSource> source = OpenFramesDir(frames);
  const core::PipelineParams params = PipelineParamsFor("combined", *source);
  core::PipelineParams narrow = params;
  narrow.ground.classify.floor_band_m = 0.02;
  const std::vector<int> expected = FloorPointsOfFolder(frames, params, narrow, 3);
  const std::vector<int> wide = FloorPointsOfFolder(frames, params, params, 3);
  int differs = 0;
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(state["timeline"][i]["floor_points"].get<int>(), expected[i]) << i;
    differs += expected[i] != wide[i];
    // the folder carries the truth: every frame is scored
    EXPECT_GE(state["timeline"][i]["floor_iou"].get<double>(), 0) << i;
  }
  EXPECT_GE(differs, 2);  // the narrow band drops floor points after the change
  // walk mode is refused, with the reason on screen; the user stays on the recorded path
  EXPECT_FALSE(state["walking"].get<bool>());
  EXPECT_NE(state["message"].get<std::string>().find("frames folder"), std::string::npos)
      << state["message"];
  // the device view: floor green where the folder's frames have floor
  const Image shot = ReadPng(dir / "shot.png");
  const json d = state["device_image"];
  int green = 0, pixels = 0;
  for (int y = d[1].get<int>(); y < d[3].get<int>(); ++y)
    for (int x = d[0].get<int>(); x < d[2].get<int>(); ++x)
      green += IsGreen(shot.At(x, y)), ++pixels;
  ASSERT_GT(pixels, 1000);  // the image drawn at least 1:1 (172 x 224)
  EXPECT_GT(green, pixels / 10) << "the labels view shows little floor green";
}

TEST(SimWindow, FramesNeedsAFolder) {
  const fs::path dir = TempDir("sim_frames_bad");
  const Result missing = RunVwc("sim frames --screenshot " + (dir / "x.png").string());
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.output.find("vwc sim frames DIR"), std::string::npos) << missing.output;
  const Result empty =
      RunVwc("sim frames " + dir.string() + " --screenshot " + (dir / "x.png").string());
  EXPECT_EQ(empty.status, 1);
  EXPECT_NE(empty.output.find("frames.json"), std::string::npos) << empty.output;
  EXPECT_FALSE(fs::exists(dir / "x.png"));  // no half-written output
}

std::string Output(const std::string& command) {
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  pclose(pipe);
  return out;
}

TEST(SimWindow, BadSceneFileLeavesTheSceneAndSaysWhy) {
  const fs::path dir = TempDir("sim_bad_scene");
  std::ofstream(dir / "broken.yaml") << "name: broken\nduration_s: -1\n";
  // the window (the engine behind it): the message names the file, the running scene goes on
  {
    window::EngineOptions o;
    o.scene = "empty_room";
    o.manual = true;
    o.audio = false;
    window::Engine engine(o);
    engine.AdvanceFrames(1);
    engine.OpenScene((dir / "broken.yaml").string());
    engine.AdvanceFrames(4);
    const std::shared_ptr<const window::Snapshot> s = engine.Latest();
    EXPECT_NE(s->status.message.find("broken.yaml"), std::string::npos) << s->status.message;
    ASSERT_TRUE(s->scene);
    EXPECT_EQ(s->scene->name, "empty_room");
    EXPECT_EQ(s->status.frames, 5);  // one frame, then four more of the same scene
  }
  // a headless script's `open` of it: refused before the run, exit 1, no picture
  std::ofstream(dir / "script.txt") << "0.4 open " << (dir / "broken.yaml").string() << "\n";
  const Result r = RunVwc("sim empty_room --seconds 1 --screenshot " + (dir / "x.png").string() +
                          " --script " + (dir / "script.txt").string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_EQ(r.output.rfind("vwc: " + (dir / "script.txt").string() + ":1: open: ", 0), 0u)
      << r.output;
  EXPECT_NE(r.output.find("broken.yaml"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}

TEST(SimWindow, FailedRecordEndsAHeadlessRunWithAnError) {
  // a `record` that cannot write was only shown on screen, exit 0
  const fs::path dir = TempDir("sim_bad_record");
  const fs::path walk = dir / "missing" / "walk.yaml";
  std::ofstream(dir / "script.txt") << "0 walk on\n0.4 record " << walk.string() << "\n";
  const Result r = RunVwc("sim empty_room --seconds 1 --screenshot " + (dir / "x.png").string() +
                          " --script " + (dir / "script.txt").string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_EQ(r.output.rfind("vwc: " + (dir / "script.txt").string() + ":2: record: ", 0), 0u)
      << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;  // one line
  EXPECT_FALSE(fs::exists(walk));
  EXPECT_FALSE(fs::exists(dir / "x.png"));  // the run stopped before its picture
}

TEST(SimWindowModule, HeadlessVwcLoadsNoWindowLibraries) {
  // the window is a module opened on first use (scenes/module.h): vwc itself needs no X, GLFW,
  // GL or ImGui library (OSMesa, the renderer's, is not one of them) ...
  const std::string needed = Output("readelf -d " + std::string(VWC_BINARY));
  ASSERT_NE(needed.find("libc.so"), std::string::npos);  // readelf listed something
  for (const char* lib : {"libglfw", "libX11", "libGL.so", "libGLX", "libxcb", "imgui"})
    EXPECT_EQ(needed.find(lib), std::string::npos) << lib << " in\n" << needed;
  // ... and nothing it loads brings GLFW. (Debian 12's libopencv_core, which core/ needs, links
  // libGLX and with it libX11 and libxcb: those two ldd lists for any OpenCV program.)
  const std::string libs = Output("ldd " + std::string(VWC_BINARY));
  EXPECT_EQ(libs.find("libglfw"), std::string::npos) << libs;
  // a headless command run: the dynamic loader opens neither GLFW nor the window module
  const std::string loaded =
      Output("LD_DEBUG=files " + std::string(VWC_BINARY) + " scenes 2>&1 >/dev/null");
  ASSERT_NE(loaded.find("libopencv_core"), std::string::npos);  // LD_DEBUG reported the loads
  EXPECT_EQ(loaded.find("libglfw"), std::string::npos);
  EXPECT_EQ(loaded.find("libvwc_window"), std::string::npos);
}

TEST(SimParams, EveryFieldSetsAndReadsBack) {
  // the window's parameter table round-trips each field (ints and bools as whole numbers)
  core::PipelineParams p;
  for (const window::ParamValue& f : window::ParamTable(p, p)) {
    const double v = f.integer ? std::round((f.min + f.max) / 2) : (f.min + f.max) / 2;
    ASSERT_EQ(window::SetParamField(p, f.name, v), "") << f.name;
    for (const window::ParamValue& g : window::ParamTable(p, core::PipelineParams{}))
      if (g.name == f.name) {
        EXPECT_NEAR(g.value, v, 1e-6 * std::max(1.0, std::abs(v))) << f.name;
      }
  }
  EXPECT_EQ(window::SetParamField(p, "ground.no_such_field", 1), std::nullopt);
  // and the sensor profile's
  renderer::SensorProfile sensor;
  for (const window::ParamValue& f : window::SensorParamTable(sensor, sensor)) {
    const double v = f.integer ? std::round((f.min + f.max) / 2) : (f.min + f.max) / 2;
    ASSERT_EQ(window::SetSensorField(sensor, f.name, v), "") << f.name;
    for (const window::ParamValue& g : window::SensorParamTable(sensor, sensor))
      if (g.name == f.name) {
        EXPECT_NEAR(g.value, v, 1e-6 * std::max(1.0, std::abs(v))) << f.name;
      }
  }
  EXPECT_EQ(window::SetSensorField(sensor, "sensor.no_such_field", 1), std::nullopt);
}

TEST(SimWindow, ScriptedSensorRangeChangesTheFrames) {
  const fs::path dir = TempDir("sim_sensor");
  // the sensor's range cut from 4 m to 1.5 m at 0.4 s (frame 2 on): fewer returns
  const json state = Sim(dir, "office_clutter --seconds 1.2", "0.4 set sensor.max_range_m 1.5\n");
  ASSERT_EQ(state["timeline"].size(), 6u);  // 1.2 s at 5 FPS
  const auto points = [&state](int i) {
    return state["timeline"][i]["floor_points"].get<int>() +
           state["timeline"][i]["obstacle_points"].get<int>();
  };
  EXPECT_LT(points(2), points(1) * 0.9);  // the floor beyond 1.5 m is gone (it reaches ~4 m)
}

// wall_approach's frames (window::FrameHash) and their floor and obstacle points through the
// simulator and the pipeline alone, the sensor profile `changed` from frame `from` on.
struct FrameLabels {
  std::uint64_t hash = 0;
  int floor = 0, obstacle = 0;
  bool operator==(const FrameLabels&) const = default;
};
std::vector<FrameLabels> LabelsWithSensor(const renderer::SensorProfile& changed, int from,
                                          int frames) {
  const scenes::Scene scene = scenes::LoadScene("wall_approach");
  const renderer::SensorProfile profile = renderer::LoadSensorProfile(scene.sensor);
  renderer::Simulator before(scene, profile, {1, true, 0.2});
  renderer::Simulator after(scene, changed, {1, true, 0.2});
  core::PipelineParams params;
  params.ground.line = eval::LineSearchFor(profile, params.ground.line);
  core::MethodState tracker;  // what the method carries between frames
  std::vector<FrameLabels> labels;
  for (int i = 0; i < frames; ++i) {
    const renderer::SimFrame f = (i < from ? before : after).Frame(i);
    const core::FrameResult r = core::RunPipeline(f.frame, params, &tracker);
    labels.push_back({window::FrameHash(f.frame)});
    for (core::PointLabel l : r.ground.labels) {
      labels.back().floor += l == core::PointLabel::kFloor;
      labels.back().obstacle += l == core::PointLabel::kObstacle;
    }
  }
  return labels;
}

TEST(SimWindow, ScriptedSensorFieldsOfEveryGroupChangeTheFramesAsTheSimulatorWould) {
  // one new field per group, set at 0.4 s (frame 2 on): the motion over the exposure, the pose
  // errors (a Gauss-Markov tilt bias), the camera's focal length; in wall_approach, whose phone
  // walks towards the wall from 1.2 s on (the motion needs it to move)
  renderer::SensorProfile motion = renderer::LoadSensorProfile("phab2pro");
  renderer::SensorProfile pose = motion, camera = motion;
  motion.motion.enabled = true, motion.motion.exposure_s = 0.1;
  pose.pose.enabled = true, pose.pose.gravity_bias_deg = 5;
  camera.intrinsics.fx_px = camera.intrinsics.fy_px = 180;
  const std::vector<std::pair<std::string, renderer::SensorProfile>> cases = {
      {"0.4 set sensor.motion.enabled 1\n0.4 set sensor.motion.exposure_s 0.1\n", motion},
      {"0.4 set sensor.pose.enabled 1\n0.4 set sensor.pose.gravity_bias_deg 5\n", pose},
      // and an impossible principal point (outside the 224 px wide image) refused on screen
      {"0.4 set sensor.intrinsics.fx_px 180\n0.4 set sensor.intrinsics.fy_px 180\n"
       "0.6 set sensor.intrinsics.cx_px 300\n",
       camera}};
  const std::vector<FrameLabels> unchanged =
      LabelsWithSensor(renderer::LoadSensorProfile("phab2pro"), 0, 12);
  for (const auto& [script, profile] : cases) {
    const fs::path dir = TempDir("sim_sensor_group");
    const json state = Sim(dir, "wall_approach --seconds 2.4", script);
    ASSERT_EQ(state["timeline"].size(), 12u) << script;  // 2.4 s at 5 FPS
    const std::vector<FrameLabels> expected = LabelsWithSensor(profile, 2, 12);
    int differs = 0;
    for (int i = 0; i < 12; ++i) {
      EXPECT_EQ(state["timeline"][i]["frame_hash"].get<std::uint64_t>(), expected[i].hash)
          << script << i;
      EXPECT_EQ(state["timeline"][i]["floor_points"].get<int>(), expected[i].floor) << script << i;
      EXPECT_EQ(state["timeline"][i]["obstacle_points"].get<int>(), expected[i].obstacle)
          << script << i;
      differs += expected[i].hash != unchanged[i].hash;
    }
    EXPECT_GE(differs, 8) << script;  // the field changes every frame from the change on (10)
  }
  const fs::path dir = TempDir("sim_sensor_refused");
  const json state = Sim(dir, "wall_approach --seconds 0.8", cases[2].first);
  EXPECT_NE(state["message"].get<std::string>().find("sensor.intrinsics.cx_px 300 refused"),
            std::string::npos)
      << state["message"];
  EXPECT_EQ(state["params"]["sensor.intrinsics.cx_px"].get<double>(),
            camera.intrinsics.cx_px);  // kept: the Phab 2 Pro's 111.951 (core/intrinsics.h)
}

TEST(SimWindow, EditedParametersAreKeptBetweenRunsAndADamagedFileFallsBack) {
  const fs::path dir = TempDir("sim_kept");
  setenv("XDG_CONFIG_HOME", dir.c_str(), 1);  // the kept values beside the layout, here
  const fs::path file = dir / "vwc" / "sim_params.ini";
  const std::string band = "classify.floor_band_m";
  const std::string args = "empty_room --seconds 0.4 --keep-params";
  // set, exit, reopen: the value kept (2 cm instead of the 7 cm floor band of §3.2.2)
  Sim(dir, args, "0 set " + band + " 0.02\n");
  EXPECT_NE(ReadAll(file).find(band + "=0.02"), std::string::npos) << ReadAll(file);
  EXPECT_DOUBLE_EQ(Sim(dir, args)["params"][band].get<double>(), 0.02);
  // a run without --keep-params neither reads nor writes them (headless runs are reproducible)
  EXPECT_DOUBLE_EQ(Sim(dir, "empty_room --seconds 0.4")["params"][band].get<double>(), 0.07);
  // reset all: the next run starts from the defaults
  Sim(dir, args, "0 reset\n");
  EXPECT_DOUBLE_EQ(Sim(dir, args)["params"][band].get<double>(), 0.07);
  // a damaged file: one line on screen naming it, the defaults, no crash
  std::ofstream(file) << band << "=0.02\nground.ransac.max_iterations=many\n";
  const json damaged = Sim(dir, args);
  EXPECT_NE(damaged["params_notice"].get<std::string>().find("sim_params.ini:2"), std::string::npos)
      << damaged["params_notice"];
  EXPECT_DOUBLE_EQ(damaged["params"][band].get<double>(), 0.07);  // the first line undone too
  // an unknown field the same
  std::ofstream(file) << "ground.no_such_field=1\n";
  const json unknown = Sim(dir, args);
  EXPECT_NE(unknown["params_notice"].get<std::string>().find("unknown field ground.no_such_field"),
            std::string::npos)
      << unknown["params_notice"];
  unsetenv("XDG_CONFIG_HOME");
}

// scanner_sweep's first 6 s through the engine (the device alone, no window), its radar and
// buzz into a loopback device; the frames' vibration in `vibrating`.
StereoAudio EngineSound(bool buzz, std::vector<bool>& vibrating) {
  constexpr int kFrames = 30;  // 6 s at 5 FPS
  LoopbackSink sink;
  {
    window::EngineOptions o;
    o.scene = "scanner_sweep";
    o.manual = true;
    o.sound = &sink;
    window::Engine engine(o);
    engine.SetBuzz(buzz);
    engine.AdvanceFrames(kFrames);
    vibrating.clear();
    for (const window::TimelineSample& t : engine.Latest()->timeline)
      vibrating.push_back(t.vibration);
  }
  return sink.Render(0, kFrames * 0.2);
}

TEST(SimWindow, BuzzSoundsThroughTheLoopbackDeviceWhileVibrating) {
  std::vector<bool> vibrating, vibrating_quiet;
  const StereoAudio loud = EngineSound(true, vibrating);
  const StereoAudio quiet = EngineSound(false, vibrating_quiet);
  ASSERT_EQ(vibrating, vibrating_quiet);
  ASSERT_EQ(loud.samples.size(), quiet.samples.size());
  // what the buzz adds per frame: its peak over the frame (the radar is the same in both runs)
  const auto added = [&](int frame, double from_s, double to_s) {
    float peak = 0;
    const auto first = static_cast<std::size_t>((frame * 0.2 + from_s) * loud.rate_hz);
    const auto last = static_cast<std::size_t>((frame * 0.2 + to_s) * loud.rate_hz);
    for (std::size_t i = 2 * first; i < 2 * last; ++i)
      peak = std::max(peak, std::abs(loud.samples[i] - quiet.samples[i]));
    return peak;
  };
  int on = 0, off = 0;
  for (int i = 1; i < 30; ++i) {
    if (vibrating[i - 1] && vibrating[i]) {
      // on through the whole frame: the rumble's -20 dBFS (RumbleParams), within a factor of 3
      EXPECT_GT(added(i, 0, 0.2), 0.03f) << i;
      ++on;
    }
    if (!vibrating[i - 1] && !vibrating[i]) {
      // off through the frame, after the 5 ms tail of a buzz that stopped before it: silence
      EXPECT_LT(added(i, 0.01, 0.2), 1e-4f) << i;
      ++off;
    }
  }
  EXPECT_GE(on, 2);    // scanner_sweep vibrates for 4 frames from 4 s on (the sweep's obstacle)
  EXPECT_GE(off, 20);  // and not before
}

// The engine's status, polled from this (the UI) thread until `done` holds or 60 s pass.
template <typename Done>
window::EngineStatus WaitFor(const window::Engine& engine, Done done) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  window::EngineStatus status = engine.Latest()->status;
  while (!done(status) && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    status = engine.Latest()->status;
  }
  if (!done(status)) ADD_FAILURE() << "the engine did not get there in 60 s";
  return status;
}

double ParamOf(const window::Snapshot& snapshot, const std::string& name) {
  for (const window::ParamValue& p : snapshot.params)
    if (p.name == name) return p.value;
  return NAN;
}

// The window's engine as the window drives it (no display: the device renders on OSMesa): paced
// by the wall clock on its device thread, the live radar on OpenAL's null device from the live
// sink's thread, the controls set and the snapshots read from this thread meanwhile (the threads
// ThreadSanitizer checks, scripts/sanitize.sh thread).
TEST(Engine, PacedRunTakesTheUiThreadsControlsAndPlaysTheLiveRadar) {
  window::EngineOptions o;
  o.scene = "empty_room";  // o.audio: true, o.manual: false, as `vwc sim` opens the window
  window::Engine engine(o);
  // at 1x the live sink opens on the default (null) device: OpenAL Soft 1.19's default output
  // rate, 44.1 kHz (a playback device takes the asked rate as a hint), with the KEMAR set for it
  const window::EngineStatus first = WaitFor(engine, [](const auto& s) { return s.frames >= 3; });
  ASSERT_GE(first.frames, 3);  // 0.6 s of scene at 5 FPS (§3.1)
  EXPECT_EQ(first.audio, "audio: HRTF radar on the default output (44100 Hz, HRTF default-44100)");
  // a parameter set here reaches the device thread at its next frame
  const std::string band = "classify.floor_band_m";
  ASSERT_TRUE(engine.SetParam(band, 0.05));
  engine.SetAudio(false, 0.5);  // the volume changed: the live sink opened again
  const std::int64_t set_at = engine.Latest()->status.frames;
  WaitFor(engine, [&](const auto& s) { return s.frames >= set_at + 2; });
  EXPECT_DOUBLE_EQ(ParamOf(*engine.Latest(), band), 0.05);  // set above
  // paused: no frame runs until a step asks for one
  engine.SetPlaying(false);
  std::this_thread::sleep_for(std::chrono::seconds(1));  // the frame under way, if any, ends
  const std::int64_t paused = engine.Latest()->status.frames;
  std::this_thread::sleep_for(std::chrono::milliseconds(600));  // three periods of 0.2 s
  EXPECT_EQ(engine.Latest()->status.frames, paused);
  engine.StepFrame();
  EXPECT_EQ(WaitFor(engine, [&](const auto& s) { return s.frames > paused; }).frames, paused + 1);
  // as fast as possible (speed 0): no live radar, the frames as fast as the device runs
  engine.SetSpeed(0);
  engine.SetPlaying(true);
  const std::int64_t fast_from = engine.Latest()->status.frames;
  const window::EngineStatus fast =
      WaitFor(engine, [&](const auto& s) { return s.frames >= fast_from + 10; });
  EXPECT_GE(fast.frames, fast_from + 10);
  EXPECT_DOUBLE_EQ(fast.speed, 0);  // set above
  // a restart asked for while paused: the device built again, its first frame run, no other
  engine.SetPlaying(false);
  engine.Restart();
  const window::EngineStatus restarted =
      WaitFor(engine, [](const auto& s) { return !s.playing && s.frames == 1; });
  EXPECT_EQ(restarted.frames, 1);  // next_index after frame 0
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  EXPECT_EQ(engine.Latest()->status.frames, 1);
  EXPECT_DOUBLE_EQ(ParamOf(*engine.Latest(), band), 0.05);  // a restart keeps what was set
}

}  // namespace
}  // namespace vwc::sim
