// Drop-offs and stairs: the warning the thesis leaves to future work (§5.1, §6.2). Beside the
// pipeline and usable with every method: it reads the frame and the floor plane a method found,
// never the scene. Stairs down are "extremely dangerous" and, once the user is close, the first
// step becomes "the floor" (Fig. 5.7); here the floor plane is followed outwards along the
// direction the user faces until it ends where it should still be visible.
//
// Per frame, in the tactile sector (the heading +- sector_half_width_deg, §3.3.2) and up to
// range_m ahead, every pixel is put into a 0.1 m bin of ground distance by where its ray meets the
// floor plane:
//   expected  the pixels of a ray grid over the image whose ray meets the plane in the bin;
//   floor     returns within the floor band of the plane (§3.2.2);
//   below     returns beyond the plane, more than the band below it (a drop, a hole, a step down);
//   above     returns in front of the plane (an obstacle or a step up): the floor behind is hidden.
// The floor ends at the first bin, after floor was seen, where more returns lie below the plane
// than on it (a drop), or where the returns stop although the floor's own falloff with distance
// says they should come back, and no floor comes back farther out (a gap the light does not
// return from: a platform edge over nothing in range). A floor that rises in steps
// (Figs. 5.8, 5.10) is two or more level surfaces above the plane, each higher and farther than
// the last, the steps rising alike: stairs up.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/ground_detection.h"
#include "core/sensor_frame.h"
#include "core/warnings.h"

namespace vwc::core {

struct HazardParams {
  double range_m = 3.0;                 // how far ahead the floor is followed (issue 14 default)
  double sector_half_width_deg = 10.0;  // the tactile sector, +-10 deg (TactileParams, §3.3.2)
  double bin_m = 0.1;                   // ground-distance bins of the floor profile
  double max_slant_range_m = 4.0;       // the sensor's range: nothing returns from beyond it
                                        //   (Phab 2 Pro profile max_range_m), so no floor is
                                        //   expected there
  double floor_band_m = 0.07;           // a return within 7 cm of the plane is floor (§3.2.2)
  int ray_stride_px = 2;                // the expected grid: every 2nd pixel in both directions
  double min_expected_px = 24;          // a bin is judged only when this many pixels should see it
  double min_unhidden_fraction = 0.25;  // and at least a quarter of them are not hidden
  double floor_fraction = 0.5;          // a bin is floor when half of its unhidden pixels are floor
  double gap_return_ratio = 0.25;  // a gap: returns fall under 25 % of the floor's predicted rate
  double min_predicted_returns = 20;  // ... where at least this many should have come back
  double resume_min_px = 5;           // ... and fewer floor returns than this farther out (beyond
                                      //   a drop-off none at all: nothing is at the floor's height)
  double min_step_m = 0.1;            // a level surface at least 0.1 m above the plane, and steps
  double max_step_m = 0.25;           //   of at most 0.25 m between levels (a stair's rise)
  double rise_tolerance_m = 0.04;     // the steps of a flight rise alike, to within 4 cm
  double min_going_m = 0.15;  // and each tread begins 0.15-0.5 m beyond the last (a stair's going,
  double max_going_m = 0.5;   //   0.22-0.35 m by building codes, with room for the noise of the
                              //   nearest return)
  double level_bin_m = 0.02;  // height bins of the level search
  double riser_bin_m = 0.05;  // ground-distance columns of the riser search
  double min_level_depth_m = 0.12;     // a level surface runs at least 12 cm away from the user
  int min_level_points = 12;           // and holds this many returns
  double min_confidence = 0.5;         // a hazard is reported from this confidence on
  std::size_t max_plane_points = 512;  // the floor plane of a method without one (v-disparity
                                       //   alone) is fitted to at most this many floor points
};

// The floor profile of one frame along the heading (for tests, pictures and the window).
struct FloorProfile {
  std::vector<double> expected, floor, below, above;  // pixels per bin, full-image scale
};

// The ground distance at which the floor plane ends ahead, from the device's own data: the
// frame and the floor plane its method found (ground.plane, in ground.R_gl_camera's frame, whose
// optical axis gives the heading as core::HeadingDeg). Nothing without an accepted plane or a
// heading. `profile`, when given, receives the floor profile.
Hazard DetectHazard(const SensorFrame& frame, const GroundDetectionResult& ground,
                    const HazardParams& params = {}, FloorProfile* profile = nullptr);

}  // namespace vwc::core
