// Real recordings as a regression suite (issue 11 part 3): a manifest of depth frames from other
// cameras, each with a floor plane, and every method of the pipeline scored against that plane's
// 7 cm band, beside a peer that is not one of the device's methods (a plain RANSAC plane whose
// normal lies near gravity). The frames are read in sim/ (PCDs need its PCL module); here are the
// manifest, the truth, the peer and the scores.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/ground_detection.h"
#include "core/input/json_file.h"
#include "core/intrinsics.h"
#include "core/sensor_frame.h"
#include "eval/metrics.h"

namespace vwc::eval {

// One recording of a manifest (eval/real/README.md "The manifest format").
struct RealRecording {
  std::string name;
  std::filesystem::path file;  // the manifest's "file", resolved against the manifest's folder
  std::string description;
  core::Intrinsics intrinsics;   // fx, fy, cx, cy and width x height of the manifest; no distortion
  Eigen::Vector4d floor_plane;   // a x + b y + c z + d = 0 in the camera frame, |(a, b, c)| = 1
  Eigen::Vector3d gravity_down;  // gravity in the camera frame, pointing down (any length)
  double depth_scale = 0;        // a PNG's stored units per metre (TUM: 5000); 0 for a PCD
  bool IsPng() const;
};

struct RealManifest {
  std::filesystem::path path;
  std::string about;
  std::vector<RealRecording> recordings;
};

// Reads and checks a manifest. Throws input::InputError "FILE:LINE:COL: recordings[i].field:
// what is wrong" for the first bad field (a missing or non-finite number, a plane normal that is
// not unit within 0.01, a size or focal length that is not positive, a file that does not exist,
// a PNG without depth_scale or a PCD with one), or when the file is missing or not JSON.
RealManifest ReadRealManifest(const std::filesystem::path& path);
// The same from parsed JSON; `path` names the manifest in messages and anchors the files; without
// `text` (a manifest made in memory) the messages are "FILE: recordings[i].field: what".
RealManifest RealManifestFromJson(const nlohmann::json& json, const std::filesystem::path& path,
                                  std::string_view text = {});

// eval/real/recordings.json of the source tree (set at build time, overridable with
// $VWC_REAL_MANIFEST).
std::filesystem::path DefaultRealManifest();

struct RealScoreParams {
  double floor_band_m = 0.07;      // truth: valid points within 7 cm of the plane (§3.2.2's band)
  double peer_max_angle_deg = 15;  // the peer's plane normal within 15 deg of gravity (issue 11)
  core::RansacParams ransac;       // the peer's threshold and iterations: core's (§4.3.3)
};

// Per point of the frame: valid (finite, z > 0) and within band_m of the plane.
std::vector<bool> FloorTruth(const core::SensorFrame& frame, const Eigen::Vector4d& plane,
                             double band_m);

// Floor as the positive class over the valid points: labels against the truth (frames = 1).
Counts FloorCounts(const core::SensorFrame& frame, const std::vector<core::PointLabel>& labels,
                   const std::vector<bool>& truth);

// The peer, not a device method: PCL's RANSAC (SampleConsensusModelPerpendicularPlane, the
// threshold and iterations of params.ransac, PCL's fixed seed) over every valid point for a
// plane whose normal is within peer_max_angle_deg of gravity; floor = within floor_band_m of it.
// Every valid point is an obstacle when no plane is found.
std::vector<core::PointLabel> GravityRansacLabels(const core::SensorFrame& frame,
                                                  const RealScoreParams& params = {});
// The peer's name in reports.
inline constexpr const char* kPeerKey = "peer_gravity_ransac";
inline constexpr const char* kPeerLabel = "peer: gravity RANSAC (not a device method)";

// One method (or the peer) on one recording.
struct RealScore {
  Counts counts;        // floor_tp/fp/fn/tn, valid_points, pipeline_ms (the peer: its RANSAC time)
  std::string verdict;  // the plane verdict (core::VerdictName); "" for the peer
  double plane_height_m = 0;  // the fitted plane's distance below the camera, accepted or not;
                              // 0 when none was fitted
  std::string overlay_png;    // the error view, relative to the report folder; "" when not drawn
};

struct RealResult {
  std::string recording;
  std::int64_t valid_points = 0;
  std::int64_t floor_points = 0;   // the truth's
  std::vector<RealScore> methods;  // in the report's method order
  RealScore peer;
};

// The error view of labels against the truth: correct floor green, false floor magenta, missed
// floor yellow, other points grey; drawn in sim/ (sim/io/overlay.h), which eval may not include.
using ErrorPictureHook = std::function<std::string(
    const core::OrganizedCloud&, const std::vector<core::PointLabel>&, const std::vector<bool>&)>;

struct RealPicture {
  std::string path;  // relative to the report folder
  std::string png;
};

struct RealScored {
  RealResult result;
  std::vector<RealPicture> pictures;
};

// Every method (the geometric Hough window, as `vwc run --cloud`) and the peer on the frame of
// one recording, against its plane.
RealScored ScoreRecording(const RealRecording& recording, const core::SensorFrame& frame,
                          const std::vector<core::Method>& methods,
                          const ErrorPictureHook& picture = {}, const RealScoreParams& params = {});

// report.json's "real" entry of one recording, and back (every field typed and checked; throws
// input::InputError naming the field and, with the file's text, its position).
nlohmann::ordered_json ToJson(const RealResult& result, const std::vector<core::Method>& methods);
RealResult RealResultFromJson(const input::JsonAt<nlohmann::ordered_json>& json,
                              const std::vector<core::Method>& methods);

// real.csv: one row per recording and method (the peer last, as peer_gravity_ransac).
std::string RealCsv(const std::vector<RealResult>& results,
                    const std::vector<core::Method>& methods);

}  // namespace vwc::eval
