// A walk for ParaView (`vwc run --vtk`): each frame's labelled cloud and the scene's meshes as VTK
// XML PolyData (.vtp), and a .pvd collection that plays the clouds as a time series. The VTK side
// is the module vwc_vtk_io (sim/io/vtk_export_vtk.cpp), opened on first use (scenes/module.h), so
// that only a process that writes or reads .vtp loads VTK.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/sensor_frame.h"
#include "scenes/scene.h"

namespace vwc::sim {

// One frame's cloud in the world frame (z up, the scene's axes), a label per point.
struct VtkCloud {
  std::vector<Eigen::Vector3f> points_world;
  std::vector<std::uint8_t> labels;  // core::PointLabel: 0 no return, 1 floor, 2 obstacle
  std::vector<std::uint8_t> truth;   // the true surface's scenes::SemanticClass; empty: unknown
};

// The frame's points in the world frame: T_world_device R_device_camera p (core/frames.h).
std::vector<Eigen::Vector3f> WorldPoints(const core::SensorFrame& frame);

// Writes `cloud` as .vtp: vertices with the point arrays "label" and, when known, "truth".
void WriteCloudVtp(const std::filesystem::path& path, const VtkCloud& cloud);
// Reads a .vtp written by WriteCloudVtp back (for tests and tools). Throws std::runtime_error
// naming the file when it cannot.
VtkCloud ReadCloudVtp(const std::filesystem::path& path);

// Writes the scene's static meshes as one .vtp of triangles, with the cell arrays "object_id"
// and "semantic".
void WriteSceneVtp(const std::filesystem::path& path, const scenes::Scene& scene);

// A .pvd collection: one DataSet per (time, part, file), the files relative to the .pvd; the
// parts of one time step are shown together.
struct PvdEntry {
  double time_s = 0;
  std::string file;
  int part = 0;
};
std::string PvdText(const std::vector<PvdEntry>& entries);

}  // namespace vwc::sim
