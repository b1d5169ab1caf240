// What the window draws: plain data made by the device thread (sim/engine/engine.h) and read by
// the panels (sim/window/panels.h). A Snapshot is immutable once published; the UI holds a
// shared_ptr to the latest one and never waits for the next. Header only, no functions to link:
// the window module (vwc_window) reads these without linking the device's code.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/ground_detection.h"

namespace vwc::sim::window {

// What the device view shows (panel 2).
enum class DeviceViewMode { kDepth = 0, kLabels = 1, kTruth = 2, kError = 3 };
inline constexpr int kDeviceViewModes = 4;
inline constexpr const char* kDeviceViewModeNames[kDeviceViewModes] = {"depth", "labels", "truth",
                                                                       "error"};

struct Rgb8 {
  std::uint8_t r = 0, g = 0, b = 0;
};

// A segment over the v-disparity image: x = disparity index, y = row.
struct Segment {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// One burst of the radar in the frame's warning cycle (core::SoundEvent).
struct RadarBurst {
  int bin = 0;
  double start_s = 0;
  double duration_s = 0;
  double distance_m = 0;
};

// A point of the labelled cloud in the world (z up): floor green, obstacles red to yellow by
// distance (§4.3.1).
struct CloudPoint {
  Eigen::Vector3f world_m = Eigen::Vector3f::Zero();
  Rgb8 colour;
};

// A triangle of the scene for the world view and the map .
struct SceneTriangle {
  std::array<Eigen::Vector3f, 3> v;
  std::uint8_t semantic = 0;  // scenes::SemanticClass
};

// Everything one device frame showed (the panels of one instant; the timeline scrubs over these).
struct FrameView {
  int index = 0;
  double time_s = 0;
  // the device pose (scenes::DevicePose): the depth camera's centre and how it is held
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double yaw_deg = 0, tilt_deg = 0, roll_deg = 0;
  std::array<Eigen::Vector3f, 4> frustum_m;  // the far corners of the view (world, 2 m ahead)
  // panel 2: the image as the phone displays it, one RGB image per DeviceViewMode
  int image_width_px = 0, image_height_px = 0;
  std::array<std::vector<std::uint8_t>, kDeviceViewModes> images;
  // panel 3: the v-disparity map (grey RGB, rows x bins) and its lines
  int vd_rows = 0, vd_bins = 0;
  std::vector<std::uint8_t> vd_rgb;
  std::vector<Segment> hough_lines;     // every Hough line, strongest first
  std::vector<Segment> accepted_lines;  // inside the window
  std::optional<Segment> chosen_line;   // the floor line
  Segment window_min, window_max;       // the window's border-crossing bounds
  // panel 4: per sector the CPH's and the truth's nearest obstacle, +inf where none
  std::vector<double> cph_m, true_m;
  double heading_deg = 270;            // the tactile heading (CPH angle)
  double tactile_half_width_deg = 10;  // core::TactileParams
  double tactile_distance_m = 1;
  bool vibration = false;  // the vibrator after this frame's warning cycles
  std::vector<RadarBurst> bursts;
  // the frame's figures
  std::optional<double> floor_iou;
  double valid_fraction = 0;  // returns per pixel
  core::StageTimes times;
  std::string verdict;
  int floor_points = 0, obstacle_points = 0;
  // panel 1: the labelled cloud and the fitted floor (world z of the plane, when accepted)
  std::vector<CloudPoint> cloud;
  std::optional<double> floor_plane_z_m;
  std::vector<SceneTriangle> moving;  // the moving bodies (people) where they are at time_s
};

struct SceneGeometry {
  std::string name;
  std::string source_file;               // "" for a scene built in code
  std::vector<SceneTriangle> triangles;  // the static objects (FrameView::moving the others)
  Eigen::Vector2f min_m = Eigen::Vector2f::Zero(), max_m = Eigen::Vector2f::Zero();  // footprint
};

// One row of the timeline (panel 6).
struct TimelineSample {
  double time_s = 0;
  float floor_iou = -1;  // -1: nothing to score
  float valid_fraction = 0;
  float total_ms = 0;
  bool vibration = false;
  int bursts = 0;
  int floor_points = 0, obstacle_points = 0;  // the frame's labels
  std::uint64_t frame_hash = 0;               // what the sensor delivered (FrameHash)
};

// A field of the pipeline's parameters, editable live (panel 7).
struct ParamValue {
  std::string name;  // "ground.ransac.distance_threshold_m"
  double value = 0;
  double default_value = 0;
  double min = 0, max = 1;
  bool integer = false;  // ints and bools (0/1) and enums (their index)
  std::string comment;   // unit and source
};

// What the device thread is doing.
struct EngineStatus {
  bool playing = true;
  double speed = 1;  // simulated seconds per wall second; 0: as fast as possible
  bool walking = false;
  bool manual = false;  // headless: frames run only when asked (deterministic)
  std::int64_t frames = 0;
  double realtime_factor = 0;  // simulated seconds per second of the device thread's work
  std::string method, window_mode, timing;
  std::vector<std::string> methods;  // the method control's choices: the registered methods
  std::uint64_t seed = 1;
  bool noise = true;
  std::string audio;  // one line: the output device, or why there is none
  bool muted = false;
  double volume = 1;
  bool buzz = false;  // the vibrator also heard (Host::SetBuzz)
  double walk_height_m = 1.1;
  std::string no_walk;  // why walk mode and recording are off (a frames folder); "": they are on
  std::string message;  // the last error or notice (a bad scene file, a recorded walk)
};

struct Snapshot {
  std::shared_ptr<const SceneGeometry> scene;
  std::vector<std::shared_ptr<const FrameView>> recent;  // oldest first, the latest last
  std::vector<TimelineSample> timeline;                  // every frame since the start
  std::vector<Eigen::Vector2f> path_m;                   // the device's floor position per frame
  std::vector<Eigen::Vector2f> warnings_m;               // where the vibration switched on
  std::vector<ParamValue> params;
  EngineStatus status;

  const FrameView* Latest() const { return recent.empty() ? nullptr : recent.back().get(); }
};

}  // namespace vwc::sim::window
