// The truth about drop-offs and stairs (issue 14), from the scene's geometry and never from the
// rendered frame, so that a drop the sensor cannot see still counts; and the hazard metrics of a
// run, pooled as counts and sorted samples so that shards merge exactly.
//
// The walkable floor is a height map over the floor plan: in every 2 cm cell the highest
// upward-facing surface of the floor, a ramp or a stair (scenes::IsWalkable and the stairs'
// treads) up to knee height. Solids of every other class block the way where they cut a body
// height (0.5 m, 1.0 m). From the device's place on the floor, rays fan over the tactile sector
// along the heading; each walks its cells outwards until something blocks it, and the floor ends
// where the next cell lies more than min_drop_m lower (or has no floor at all: a drop) or more
// than min_step_m higher (a step up). A ramp rises by millimetres per cell and ends nowhere.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/warnings.h"
#include "eval/hazard_metrics.h"
#include "scenes/scene.h"

namespace vwc::eval {

struct HazardTruthParams {
  double range_m = 3.0;                 // how far ahead (issue 14 default)
  double sector_half_width_deg = 10.0;  // the tactile sector (core::TactileParams, §3.3.2)
  double min_drop_m = 0.1;              // a drop: the floor falls by more than this (issue 14)
  double min_step_m = 0.1;              // a step up: it rises by more than this
  double max_support_m = 0.5;           // surfaces above knee height are not floor to step on
  double cell_m = 0.02;                 // the height map's resolution
  double ray_step_deg = 2.5;            // the fan of rays over the sector
  std::vector<double> body_heights_m = {0.5, 1.0};  // where a solid blocks the way
  // Where the device goes (its trajectory's keyframes) and how far from there the truth is asked
  // for: the map holds only the cells within reach_m of their extent, so memory follows the walk,
  // not the floor plan (a 600 m floor). None: the whole floor plan.
  std::vector<Eigen::Vector2d> device_positions_m;
  double reach_m = 0;
};

class HazardMap {
 public:
  HazardMap(const scenes::Scene& scene, const HazardTruthParams& params = {});

  // The floor's end along heading_deg (the CPH's angle convention, core::HeadingDeg) from the
  // world position (x, y) within range_m and +-half_width_deg (the params' by default).
  TrueHazard Ahead(const Eigen::Vector2d& position_m, double heading_deg,
                   std::optional<double> range_m = std::nullopt,
                   std::optional<double> half_width_deg = std::nullopt) const;

  // The walkable height at a world position (empty: no floor there), and whether a solid blocks it.
  std::optional<double> SupportAt(const Eigen::Vector2d& position_m) const;
  bool BlockedAt(const Eigen::Vector2d& position_m) const;
  // The cells the map holds (its memory: 5 bytes each).
  std::size_t CellCount() const { return support_m_.size(); }

 private:
  std::optional<std::size_t> Cell(const Eigen::Vector2d& position_m) const;
  void RasterizeSupport(const scenes::TriangleMesh& mesh);
  void RasterizeBlocking(const scenes::TriangleMesh& mesh);
  void HoldCellsInReach(int plan_width, int plan_height);

  HazardTruthParams params_;
  Eigen::Vector2d origin_m_ = Eigen::Vector2d::Zero();  // of the floor plan's grid
  int x0_ = 0, y0_ = 0;           // the first cell held, in the floor plan's grid
  int width_ = 0, height_ = 0;    // cells held
  std::vector<float> support_m_;  // NaN: no walkable surface
  std::vector<std::uint8_t> blocked_;
};

}  // namespace vwc::eval
