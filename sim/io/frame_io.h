// A folder of rendered frames, as `vwc render` writes it and `vwc run` reads it:
//   frames.json            {"scene", "seed", "sensor": {...}, "frames": [{"index", "timestamp",
//                           "pose", "gravity", "display_rotation", "cloud", ...}]}
//   cloud_NNNN.pcd         the sensor's unordered points: x y z confidence (binary PCD)
//   truth_NNNN.pcd         per point, same order: pixel object class walkable flying
//   depth_NNNN.png         measured depth, 16-bit millimetres, 0 = no return (native orientation)
//   truth_depth_NNNN.png   clean depth of the geometry, 16-bit millimetres, 0 = nothing hit
//   labels_NNNN.png        per pixel class, indexed PNG (palette in sim/io/png_io.cpp)
//   objects_NNNN.png       per pixel object id, 16-bit
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/sensor_frame.h"
#include "renderer/sensor_profile.h"
#include "renderer/simulator.h"

namespace vwc::sim {

// Per-frame file names: "<stem>_NNNN.<ext>" (cloud_0003.pcd, overlay_0003.png, ...).
std::string FrameFileName(const char* stem, int index, const char* ext);

struct FramesHeader {
  std::string scene;
  std::uint64_t seed = 1;
  bool noise = true;
  renderer::SensorProfile profile;
};

// Writes frames one by one into `dir` (a staging folder), then frames.json with Finish().
class FrameWriter {
 public:
  FrameWriter(std::filesystem::path dir, FramesHeader header);
  void Add(const renderer::SimFrame& frame);
  void Finish();

 private:
  std::filesystem::path dir_;
  FramesHeader header_;
  std::string frames_json_;  // the "frames" array entries written so far
  int count_ = 0;
};

struct FramesDir {
  FramesHeader header;
  std::vector<core::SensorFrame> frames;
  // per frame, parallel to its points: empty (no frame has a truth) or one per frame
  std::vector<std::vector<renderer::PointTruth>> truth;
};

// A frame's files, read only when the frame is wanted: what a run holds is bounded by the frames
// it plays, not by how often frames.json lists a cloud.
struct FrameFiles {
  std::filesystem::path cloud;
  std::optional<std::filesystem::path> truth;  // absent for a recording
};

// frames.json of a folder: every frame without its points, and the files that hold them.
struct FramesIndex {
  FramesHeader header;
  std::vector<core::SensorFrame> frames;  // points empty
  std::vector<FrameFiles> files;          // parallel to frames
};

// Reads frames.json of a folder written by FrameWriter, its first `max_frames` frames (0: all).
// Throws InputError naming the file and field.
FramesIndex ReadFramesIndex(const std::filesystem::path& dir, std::size_t max_frames = 0);
// Frame `i` of the index with its points, and its truth (empty without one). Throws InputError
// naming the file and field.
core::SensorFrame LoadFrame(const FramesIndex& index, std::size_t i,
                            std::vector<renderer::PointTruth>* truth);

// Reads a folder written by FrameWriter, every frame loaded. Throws InputError naming the file
// and field.
FramesDir ReadFramesDir(const std::filesystem::path& dir);

}  // namespace vwc::sim
