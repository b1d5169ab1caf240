// Procedural builders for indoor geometry. Every builder returns a closed (or floor-like open)
// triangle mesh in the world frame W (z up, metres) unless it says otherwise.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "scenes/scene.h"

namespace vwc::scenes {

// An axis-aligned rectangle on the floor, [x0, x1] x [y0, y1], as a single upward-facing quad.
struct FloorRect {
  double x0_m = 0, y0_m = 0, x1_m = 1, y1_m = 1;
};
TriangleMesh MakeFloor(const std::vector<FloorRect>& rects, double z_m = 0.0);

// A box standing on z = base_z, centred at (x, y), turned by yaw about its vertical axis.
struct BoxSpec {
  Eigen::Vector3d center_bottom_m = Eigen::Vector3d::Zero();  // centre of the bottom face
  Eigen::Vector3d size_m{1, 1, 1};                            // extent along its own x, y, z
  double yaw_deg = 0;
};
TriangleMesh MakeBox(const BoxSpec& spec);

// A vertical cylinder (poles, table legs, bins), `segments` facets around.
struct CylinderSpec {
  Eigen::Vector3d center_bottom_m = Eigen::Vector3d::Zero();
  double radius_m = 0.05;
  double height_m = 1.0;
  int segments = 16;
};
TriangleMesh MakeCylinder(const CylinderSpec& spec);

// A table: a top slab on four legs set in from the corners.
struct TableSpec {
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d top_size_m{1.2, 0.8};  // along its own x, y
  double height_m = 0.75;                // floor to the top surface
  double top_thickness_m = 0.03;
  double leg_radius_m = 0.025;  // round legs; set leg_square to use square ones
  double leg_inset_m = 0.05;    // from the edge of the top to the leg's centre
  bool leg_square = false;
  double yaw_deg = 0;
};
TriangleMesh MakeTable(const TableSpec& spec);

// A chair: seat on four legs and a backrest on one side.
struct ChairSpec {
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();
  double seat_size_m = 0.45;
  double seat_height_m = 0.45;
  double back_height_m = 0.45;  // above the seat
  double leg_size_m = 0.03;
  double yaw_deg = 0;  // the backrest is on the chair's -y side before turning
};
TriangleMesh MakeChair(const ChairSpec& spec);

// A straight flight of stairs starting at the edge `start` on the floor, going along `yaw`.
// Up: solid steps rising from z = 0. Down: treads descending below z = 0 with their risers and the
// two side walls of the stair well, plus the landing at the bottom (the floor must leave the well
// open; the scene file's floor rectangles do that).
struct StairsSpec {
  Eigen::Vector2d start_m = Eigen::Vector2d::Zero();  // centre of the first step's front edge
  double yaw_deg = 0;                                 // direction of travel, 0 = world +y
  int steps = 8;
  double rise_m = 0.17;  // height of one step
  double run_m = 0.28;   // depth of one tread
  double width_m = 1.2;
  bool down = false;
  double landing_length_m = 1.5;  // flat floor beyond the last step
};
TriangleMesh MakeStairs(const StairsSpec& spec);

// A ramp: a wedge from the floor up to `rise_m` over `length_m` along yaw.
struct RampSpec {
  Eigen::Vector2d start_m = Eigen::Vector2d::Zero();  // centre of the low edge
  double yaw_deg = 0;
  double length_m = 3.0;
  double width_m = 1.2;
  double rise_m = 0.25;
};
TriangleMesh MakeRamp(const RampSpec& spec);

// A wall from a to b on the floor, with optional door openings (gaps up to their height).
struct Opening {
  double offset_m = 0;  // from a along the wall to the opening's near side
  double width_m = 0.9;
  double height_m = 2.0;
};
struct WallSpec {
  Eigen::Vector2d a_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d b_m{1, 0};
  double height_m = 2.6;
  double thickness_m = 0.1;
  std::vector<Opening> openings;
};
TriangleMesh MakeWall(const WallSpec& spec);

// A person in their own body frame: standing on z = 0, facing +y (legs, torso, arms, head).
struct PersonSpec {
  double height_m = 1.75;
  double shoulder_width_m = 0.45;
};
TriangleMesh MakePerson(const PersonSpec& spec);

}  // namespace vwc::scenes
