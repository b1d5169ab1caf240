#include "core/hazard.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <optional>

#include "core/least_squares_plane.h"
#include "core/units.h"
#include "core/warnings.h"

namespace vwc::core {

namespace {

// Points by coordinate (x, y, z arrays).
struct Coordinates {
  std::vector<float> x, y, z;
  std::size_t size() const { return x.size(); }
  void Resize(std::size_t n) {
    for (auto* v : {&x, &y, &z}) v->resize(n);
  }
};

// The unit-z rays (x, y, 1) of a stride grid over a camera's native image, row by row.
struct Rays {
  std::vector<float> x, y;
  std::size_t size() const { return x.size(); }
};

// The ray grid of a camera and stride, made once and kept (per thread) while they stay the same.
const Rays& RayGrid(const Intrinsics& K, int stride_px) {
  struct Cache {
    Intrinsics K;
    int stride_px = 0;
    Rays rays;
  };
  thread_local Cache cache;
  const auto same = [&](const Intrinsics& a) {
    return a.width_px == K.width_px && a.height_px == K.height_px && a.fx_px == K.fx_px &&
           a.fy_px == K.fy_px && a.cx_px == K.cx_px && a.cy_px == K.cy_px && a.k1 == K.k1 &&
           a.k2 == K.k2 && a.k3 == K.k3 && a.p1 == K.p1 && a.p2 == K.p2;
  };
  if (cache.stride_px == stride_px && same(cache.K)) return cache.rays;
  cache.K = K, cache.stride_px = stride_px, cache.rays = {};
  for (int v = stride_px / 2; v < K.height_px; v += stride_px)
    for (int u = stride_px / 2; u < K.width_px; u += stride_px) {
      const Eigen::Vector3d ray = PixelRay(K, Eigen::Vector2d(u, v));
      cache.rays.x.push_back(static_cast<float>(ray.x()));
      cache.rays.y.push_back(static_cast<float>(ray.y()));
    }
  return cache.rays;
}

// The floor plane and the sector, in the translated OpenGL world of the frame (y up).
struct Sector {
  Eigen::Matrix3f R;         // R_gl_camera
  Eigen::Vector3f n;         // plane normal, up
  float d = 0;               // n.p + d = 0: d is the device's height above the plane
  Eigen::Vector2f ahead_xz;  // the heading on the ground, unit (x, z)
  float cos_half_sq = 1;     // cos^2 of the sector's half width
  float range_m = 0, max_slant_m = 0, per_bin = 10;  // per_bin: 1 / the bin size
  int bins = 0;

  // Where a ray from the device through a point (gx, gy, gz) of the gravity frame meets the
  // plane: the bin of ground distance, or kOutside when the ray leaves the sector ahead (or the
  // point is NaN: not in front of the camera), or kNowhere when it meets the plane nowhere within
  // the range and the sensor's reach (level or rising, or beyond). Within the sector, `ground_m`
  // and `height_m` receive the point's own ground distance and height above the plane.
  static constexpr int kOutside = -2, kNowhere = -1;
  int BinOf(float gx, float gy, float gz, float& ground_m, float& height_m) const {
    // 1. in the sector: within the half width of the heading on the ground (NaN fails)
    const float along = gx * ahead_xz.x() + gz * ahead_xz.y(), ground_sq = gx * gx + gz * gz;
    if (!(along >= 0 && along * along >= cos_half_sq * ground_sq)) return kOutside;
    // 2. the point's own ground distance and height above the plane
    const float down = n.x() * gx + n.y() * gy + n.z() * gz;
    ground_m = std::sqrt(ground_sq), height_m = down + d;
    // 3. it meets the plane at t = d / -down times the point (d > 0): falling towards the floor,
    //    nearer than the range on the ground and the sensor's reach in slant
    if (!(down < 0)) return kNowhere;
    const float t = -d / down, meet_ground_m = ground_m * t;
    if (!(meet_ground_m < range_m)) return kNowhere;
    if (!((ground_sq + gy * gy) * t * t <= max_slant_m * max_slant_m)) return kNowhere;
    // 4. its bin, the last one at most (float rounding at the range's end)
    return static_cast<int>(std::min(meet_ground_m * per_bin, static_cast<float>(bins - 1)));
  }
  // The point on the plane at a ground distance and bearing (relative to the heading).
  Eigen::Vector3f OnPlane(double ground_m, double bearing_deg) const {
    const double beta = std::atan2(ahead_xz.y(), ahead_xz.x()) + bearing_deg * kDegToRad;
    const float x = static_cast<float>(ground_m * std::cos(beta));
    const float z = static_cast<float>(ground_m * std::sin(beta));
    return {x, -(d + n.x() * x + n.z() * z) / n.y(), z};
  }
  // Direction of a ground point relative to the heading, degrees, negative = left (SoundEvent).
  double RelativeDeg(const Eigen::Vector3f& e) const {
    const double beta = std::atan2(e.z(), e.x()), ahead = std::atan2(ahead_xz.y(), ahead_xz.x());
    return std::remainder((beta - ahead) * kRadToDeg, 360.0);
  }
};

// The returns in the gravity frame; NaN where a point is not in front of the camera (an
// organized grid's holes are NaN already), so that BinOf puts it outside the sector.
void ToGravity(const Eigen::Matrix3f& R, const std::vector<PointXYZC>& q, Coordinates& g) {
  for (std::size_t i = 0; i < q.size(); ++i) {
    const float x = q[i].x_m, y = q[i].y_m, z = q[i].z_m;
    const float in_front = z > 0 ? 1.0f : std::numeric_limits<float>::quiet_NaN();
    g.x[i] = (R(0, 0) * x + R(0, 1) * y + R(0, 2) * z) * in_front;
    g.y[i] = (R(1, 0) * x + R(1, 1) * y + R(1, 2) * z) * in_front;
    g.z[i] = (R(2, 0) * x + R(2, 1) * y + R(2, 2) * z) * in_front;
  }
}

// The moments of the points within `band_m` of a plane (n . g + d = 0), about the plane's point
// under the device: one pass without branches, the sums in float (the loop vectorises, the sums
// reordered across lanes; float's rounding over offsets of a few metres is far below a floor's
// noise). Kept trick (issue 25) for its values, not its speed: summed in order, the plane differs
// in its last bits (drop_m of 49 of stairs_down's 75 frames with vdisparity in `vwc run`), while
// `vwc eval stairs_down kerb_drop corridor_hole --methods vdisparity` took the same CPU time
// (x1.00, 8 interleaved runs, load average 12 on 2 cores).
PlaneMoments MomentsWithinBand(const Coordinates& g, const Eigen::Vector3f& n, float d,
                               float band_m) {
  const float nx = n.x(), ny = n.y(), nz = n.z(), ox = -d * nx, oy = -d * ny, oz = -d * nz;
  float count = 0, sx = 0, sy = 0, sz = 0, xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  const float *gx = g.x.data(), *gy = g.y.data(), *gz = g.z.data();
  const std::size_t points = g.size();
#pragma omp simd reduction(+ : count, sx, sy, sz, xx, xy, xz, yy, yz, zz)
  for (std::size_t i = 0; i < points; ++i) {
    const float x = gx[i], y = gy[i], z = gz[i];
    const float w = std::abs(nx * x + ny * y + nz * z + d) <= band_m ? 1.0f : 0.0f;
    const float rx = x - ox, ry = y - oy, rz = z - oz;
    count += w, sx += w * rx, sy += w * ry, sz += w * rz;
    xx += w * rx * rx, xy += w * rx * ry, xz += w * rx * rz;
    yy += w * ry * ry, yz += w * ry * rz, zz += w * rz * rz;
  }
  Eigen::Matrix3d outer;
  outer << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  return PlaneMoments::FromSums(Eigen::Vector3d(ox, oy, oz), static_cast<std::size_t>(count),
                                Eigen::Vector3d(sx, sy, sz), outer);
}

// The floor plane of a method that labels floor without fitting one (v-disparity alone, §5.1),
// in the gravity frame, the normal up. Its floor holds the feet of obstacles and low clutter
// (§5.1, Fig. 5.2), which tilt a plain least-squares fit, so the fit is trimmed: it starts level at
// the median height of the floor points and is refitted to the points within the floor band of
// the last plane (a ramp's tilt is found in the refits).
std::optional<Eigen::Vector4f> PlaneOfFloorPoints(const Coordinates& g,
                                                  const std::vector<PointLabel>& labels,
                                                  const HazardParams& p) {
  // 1. the floor points: every k-th return, k chosen so that at most about max_plane_points of
  //    them are floor (a plane of hundreds of points is as sure as one of all of them: with
  //    2 cm of noise on a floor a metre or more deep, 512 points tilt its normal by about
  //    2 mrad, 6 mm at 3 m, a tenth of the floor band)
  const std::size_t n = std::min(labels.size(), g.size());
  const auto floor_count =
      static_cast<std::size_t>(std::count(labels.begin(), labels.begin() + n, PointLabel::kFloor));
  const std::size_t every = std::max<std::size_t>(
      1, (floor_count + p.max_plane_points - 1) / std::max<std::size_t>(1, p.max_plane_points));
  Coordinates floor;
  for (auto* v : {&floor.x, &floor.y, &floor.z}) v->reserve(floor_count / every + 1);
  const auto finite = [&](std::size_t i) {  // a return, not a hole (NaN) or a broken point
    return std::isfinite(g.x[i]) && std::isfinite(g.y[i]) && std::isfinite(g.z[i]);
  };
  for (std::size_t i = 0; i < n; i += every)
    if (labels[i] == PointLabel::kFloor && finite(i))
      floor.x.push_back(g.x[i]), floor.y.push_back(g.y[i]), floor.z.push_back(g.z[i]);
  if (floor.size() < 3) return std::nullopt;
  // 2. level, at the median height
  std::vector<float> heights = floor.y;
  std::nth_element(heights.begin(), heights.begin() + heights.size() / 2, heights.end());
  Eigen::Vector3d normal(0, 1, 0);
  double offset = -heights[heights.size() / 2];  // normal . g + offset = 0
  // 3. refitted to the points within the floor band of the last plane
  for (int round = 0; round < 3; ++round) {
    const PlaneMoments inliers =
        MomentsWithinBand(floor, normal.cast<float>(), static_cast<float>(offset),
                          static_cast<float>(p.floor_band_m));
    if (inliers.Count() < 3) return std::nullopt;
    const PlaneFit fit = inliers.Fit();
    normal = fit.normal.y() < 0 ? Eigen::Vector3d(-fit.normal) : fit.normal;
    offset = -normal.dot(fit.centroid);
  }
  return Eigen::Vector4f(normal.x(), normal.y(), normal.z(), offset);
}

// The sector and the floor plane of a frame whose returns are `g` in the gravity frame.
std::optional<Sector> SectorOf(const Coordinates& g, const GroundDetectionResult& ground,
                               const HazardParams& p) {
  // the method's plane, or, from a method that fits none, the plane of the floor it labelled
  std::optional<Eigen::Vector4f> fitted = ground.plane.coefficients;
  if (!fitted) fitted = PlaneOfFloorPoints(g, ground.labels, p);
  if (!fitted) return std::nullopt;
  const Eigen::Vector4f& plane = *fitted;
  // the heading of the optical axis, as the CPH and the tactile module take it (§3.3.2)
  const Eigen::Vector3d forward = ground.R_gl_camera.col(2);
  if (!std::isfinite(HeadingDeg(forward))) return std::nullopt;
  // the device above its floor
  if (!(plane[3] > 0)) return std::nullopt;
  Sector s;
  s.R = ground.R_gl_camera.cast<float>();
  s.n = plane.head<3>();
  s.d = plane[3];
  s.ahead_xz = Eigen::Vector2f(forward.x(), forward.z()).normalized();
  s.cos_half_sq = static_cast<float>(std::pow(std::cos(p.sector_half_width_deg * kDegToRad), 2));
  s.range_m = static_cast<float>(p.range_m),
  s.max_slant_m = static_cast<float>(p.max_slant_range_m);
  s.per_bin = static_cast<float>(1 / p.bin_m);
  s.bins = static_cast<int>(std::ceil(p.range_m / p.bin_m));
  return s;
}

// The returns above the plane in the sector by height, for the level search of StepsUp, and by
// ground distance and height, for the riser search of RisersUp.
struct Levels {
  double top_m = 0;  // up to the fourth step
  std::vector<int> count;
  std::vector<float> nearest_m, farthest_m;    // ground distances of each height bin's returns
  int columns = 0;                             // riser_bin_m columns of ground distance
  std::vector<int> cells;                      // columns x height bins
  float per_level_bin = 0, per_riser_bin = 0;  // 1 / the bin sizes (a product per return)

  Levels(const HazardParams& p, double range_m)
      : top_m(p.min_step_m + 4 * p.max_step_m),
        count(static_cast<int>(std::ceil(top_m / p.level_bin_m)), 0),
        nearest_m(count.size(), 1e9f),
        farthest_m(count.size(), -1e9f),
        columns(static_cast<int>(std::ceil(range_m / p.riser_bin_m))),
        cells(static_cast<std::size_t>(columns) * count.size(), 0),
        per_level_bin(static_cast<float>(1 / p.level_bin_m)),
        per_riser_bin(static_cast<float>(1 / p.riser_bin_m)) {}
  void Add(float height_m, float ground_m) {
    const int k =
        std::min(static_cast<int>(count.size()) - 1, static_cast<int>(height_m * per_level_bin));
    ++count[k];
    nearest_m[k] = std::min(nearest_m[k], ground_m);
    farthest_m[k] = std::max(farthest_m[k], ground_m);
    const int column = std::min(columns - 1, static_cast<int>(ground_m * per_riser_bin));
    ++cells[static_cast<std::size_t>(column) * count.size() + k];
  }
};

// Where the returns lie against the plane, per bin of where their rays meet it, and the raised
// returns by height.
struct Profile {
  FloorProfile counts;
  std::vector<double> below_bearing_sum, below_depth_sum;
  Levels levels;
};

// A return above the floor band and below the levels' top: a candidate for a raised level (the
// step search), by its own ground distance.
void AddRaised(float height_m, float ground_m, const Sector& s, const HazardParams& p,
               Levels& levels) {
  if (!(height_m > p.floor_band_m) || height_m >= levels.top_m || ground_m > s.range_m) return;
  levels.Add(height_m, ground_m);
}

Profile MeasureProfile(const Intrinsics& K, const Coordinates& g, const Sector& s,
                       const HazardParams& p) {
  Profile out{{}, {}, {}, Levels(p, s.range_m)};
  FloorProfile& c = out.counts;
  for (auto* v : {&c.expected, &c.floor, &c.below, &c.above}) v->assign(s.bins, 0.0);
  out.below_bearing_sum.assign(s.bins, 0.0), out.below_depth_sum.assign(s.bins, 0.0);
  // 1. the pixels that should see the floor, from the ray grid (each stands for stride^2 pixels)
  const double weight = static_cast<double>(p.ray_stride_px) * p.ray_stride_px;
  const Rays& rays = RayGrid(K, p.ray_stride_px);
  const Eigen::Matrix3f& R = s.R;
  float ground_m = 0, h = 0;  // of the ray or return
  for (std::size_t k = 0; k < rays.size(); ++k) {
    const float x = rays.x[k], y = rays.y[k];  // z = 1, into the gravity frame
    const int b = s.BinOf(R(0, 0) * x + R(0, 1) * y + R(0, 2), R(1, 0) * x + R(1, 1) * y + R(1, 2),
                          R(2, 0) * x + R(2, 1) * y + R(2, 2), ground_m, h);
    if (b >= 0) c.expected[b] += weight;
  }
  // 2. every return, once: where its own ray meets the plane in the sector, then, for those in
  //    the sector, how far it lies from the plane, and, when raised, its height for the step
  //    search
  const float band = static_cast<float>(p.floor_band_m);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const int b = s.BinOf(g.x[i], g.y[i], g.z[i], ground_m, h);
    // outside the sector (most returns): neither in the profile nor in the step search
    if (b == Sector::kOutside) continue;
    AddRaised(h, ground_m, s, p, out.levels);
    if (b < 0) continue;
    if (h > band) {
      c.above[b] += 1;
    } else if (h >= -band) {
      c.floor[b] += 1;
    } else {
      c.below[b] += 1;
      // its ray's bearing, where it meets the plane
      out.below_bearing_sum[b] += s.RelativeDeg(Eigen::Vector3f(g.x[i], g.y[i], g.z[i]));
      out.below_depth_sum[b] += -h;
    }
  }
  return out;
}

// How often the floor returns with distance, from the floor bins seen so far: fewer and fewer
// pixels come back as the light falls off (about 1 / r^3 on a floor) and the sensor drops the
// weak ones. A line in logit(rate) over ln(distance), fitted by weighted least squares to the
// last floor bins, predicts the next bin; with fewer than three bins the last rate stands.
class FloorReturnModel {
 public:
  void Add(double distance_m, double rate, double weight) {
    bins_.push_back({std::log(distance_m), Logit(rate), weight, rate});
    if (bins_.size() > kBins) bins_.erase(bins_.begin());
  }
  bool Empty() const { return bins_.empty(); }
  double RateAt(double distance_m) const {
    if (bins_.size() < 3) return bins_.back().rate;
    double w = 0, x = 0, y = 0, xx = 0, xy = 0;
    for (const Bin& b : bins_) w += b.w, x += b.w * b.x, y += b.w * b.y;
    const double mx = x / w, my = y / w;
    for (const Bin& b : bins_)
      xx += b.w * (b.x - mx) * (b.x - mx), xy += b.w * (b.x - mx) * (b.y - my);
    const double slope = xx > 0 ? std::min(0.0, xy / xx) : 0.0;  // never rising with distance
    return 1 / (1 + std::exp(-(my + slope * (std::log(distance_m) - mx))));
  }

 private:
  static constexpr std::size_t kBins = 6;
  static double Logit(double rate) {
    const double q = std::clamp(rate, 0.01, 0.99);
    return std::log(q / (1 - q));
  }
  struct Bin {
    double x, y, w, rate;
  };
  std::vector<Bin> bins_;
};

// The floor ends: the first bin after floor where the returns fall below the plane (a drop), or
// where they stop although the floor's own falloff says they should come back, and no floor
// comes back farther out (a gap).
Hazard FloorEnd(const Profile& profile, const HazardParams& p) {
  const FloorProfile& c = profile.counts;
  const int bins = static_cast<int>(c.expected.size());
  const auto unhidden = [&](int b) { return std::max(0.0, c.expected[b] - c.above[b]); };
  // judged: enough pixels should see the bin, and not most of them hidden (the expected count
  // is sampled on the ray grid: what an obstacle hides is only known to within its noise)
  // and most returns not above the plane (an obstacle: its pixels that do not return are its
  // own, not the floor's)
  const auto judged = [&](int b) {
    return c.expected[b] >= p.min_expected_px && unhidden(b) >= p.min_expected_px / 2 &&
           unhidden(b) >= p.min_unhidden_fraction * c.expected[b] &&
           c.above[b] <= c.floor[b] + c.below[b];
  };
  const auto centre_m = [&](int b) { return (b + 0.5) * p.bin_m; };
  // the floor comes back beyond a gap: floor-level returns farther out (a dark rug, the far side
  // of a hole); beyond a drop-off nothing is at the floor's height
  const auto resumes = [&](int from) {
    double floor_beyond = 0;
    for (int f = from; f < bins; ++f) floor_beyond += c.floor[f];
    return floor_beyond >= p.resume_min_px;
  };
  FloorReturnModel model;
  bool resumed = false;  // in a silent stretch whose floor comes back farther out
  for (int b = 0; b < bins; ++b) {
    if (!judged(b)) continue;
    const double seen = unhidden(b);
    const double floor = c.floor[b] / seen, below = c.below[b] / seen;
    // 1. a drop: where the floor should continue, more returns lie below the plane than on it
    if (!model.Empty() && c.below[b] >= p.min_level_points && c.below[b] >= c.floor[b]) {
      Hazard h;
      h.kind = HazardKind::kDrop, h.distance_m = b * p.bin_m;
      h.bearing_deg = profile.below_bearing_sum[b] / c.below[b];
      h.drop_m = profile.below_depth_sum[b] / c.below[b];
      h.confidence = below / (floor + below);
      return h;
    }
    // the floor's rate here, as the floor before predicts it
    const double predicted = model.Empty() ? floor : model.RateAt(centre_m(b));
    // 2. still floor: as often as predicted (to within a half), and mostly at the floor's height
    if (floor > 0 && floor >= 0.5 * predicted && floor >= p.floor_fraction * (floor + below)) {
      model.Add(centre_m(b), floor, seen);
      resumed = false;
      continue;
    }
    // 3. a gap: the returns stop where enough should come back, and the floor does not resume
    //    (one silent stretch is judged once, where it starts: a dark rug's few returns and the
    //    far floor beyond it are not a new gap at the end of the range)
    if (model.Empty() || resumed || predicted * seen < p.min_predicted_returns) continue;
    if (floor + below > p.gap_return_ratio * predicted) continue;
    if ((resumed = resumes(b + 1))) continue;
    Hazard h;
    h.kind = HazardKind::kUnknownGap, h.distance_m = b * p.bin_m;
    h.confidence = 1.0 - (floor + below) / predicted;
    return h;
  }
  return {};
}

// A floor that rises in steps: level surfaces above the plane, each higher and farther out.
Hazard StepsUp(const Levels& in, const HazardParams& p) {
  // 1. the returns above the plane in the sector, by height (MeasureProfile)
  const std::vector<int>& count = in.count;
  const std::vector<float>&nearest = in.nearest_m, &farthest = in.farthest_m;
  const int levels = static_cast<int>(count.size());
  // 2. level surfaces: a peak of returns over three height bins that runs away from the user
  struct Level {
    double height_m, nearest_m;
  };
  std::vector<Level> found;
  std::vector<int> peak;  // the height bin of each level
  const auto sum3 = [&](int k) { return count[k - 1] + count[k] + count[k + 1]; };
  for (int k = 1; k + 1 < levels; ++k) {
    if (sum3(k) < p.min_level_points) continue;
    if (sum3(k) < sum3(k - 1) || (k + 2 < levels && sum3(k) <= sum3(k + 1))) continue;
    const float near_m = std::min({nearest[k - 1], nearest[k], nearest[k + 1]});
    const float far_m = std::max({farthest[k - 1], farthest[k], farthest[k + 1]});
    if (far_m - near_m < p.min_level_depth_m) continue;
    // a step, not a slope: between two levels the returns thin out to under half of either
    // peak (a ramp's heights run on without a valley)
    if (!peak.empty()) {
      const int valley = *std::min_element(count.begin() + peak.back() + 1, count.begin() + k);
      if (k - peak.back() < 2 || 2 * valley > std::min(count[k], count[peak.back()])) continue;
    }
    found.push_back({(k + 0.5) * p.level_bin_m, near_m});
    peak.push_back(k);
  }
  // 3. stairs: the lowest level one step above the floor, and each next one a step higher and
  if (found.empty() || found[0].height_m < p.min_step_m ||
      found[0].height_m > p.max_step_m + p.floor_band_m)
    return {};
  //    farther away, by the same rise as the first step (a flight's steps are alike)
  int steps = 1;
  for (std::size_t i = 1; i < found.size(); ++i) {
    const double rise = found[i].height_m - found[steps - 1].height_m;
    if (rise < p.min_step_m) continue;
    if (rise > p.max_step_m) break;
    // the next tread begins one going farther out (its riser), not level with this one (a box
    // on a box) nor metres beyond it (clutter behind clutter)
    const double going = found[i].nearest_m - found[steps - 1].nearest_m;
    if (going < p.min_going_m) continue;
    if (going > p.max_going_m) break;
    if (steps >= 2 && std::abs(rise - (found[1].height_m - found[0].height_m)) > p.rise_tolerance_m)
      continue;
    found[steps++] = found[i];
  }
  // two levels at least; one raised surface is an obstacle (a box, a platform) for the CPH
  if (steps < 2) return {};
  Hazard h;
  h.kind = HazardKind::kStepUp;
  h.distance_m = found[0].nearest_m;
  h.confidence = std::min(1.0, (steps + 1) / 3.0);
  return h;
}

// A riser: a face of raised returns at one ground distance, from `low_m` to `top_m` high.
struct Riser {
  double ground_m, low_m, top_m;
};

// The risers in the sector: runs of ground-distance columns whose returns spread over a step's
// height (a tread's returns lie at one height), from the 10th to the 90th percentile.
std::vector<Riser> FindRisers(const Levels& in, const HazardParams& p) {
  const std::size_t heights = in.count.size();
  std::vector<Riser> risers;
  bool open = false;  // the last column was part of the last riser
  for (int c = 0; c < in.columns; ++c) {
    const int* cell = in.cells.data() + static_cast<std::size_t>(c) * heights;
    const int n = std::accumulate(cell, cell + heights, 0);
    if (n < p.min_level_points) {  // too few returns for a face (most columns: none)
      open = false;
      continue;
    }
    // 1. the column's 10th and 90th percentile heights
    double low_m = 0, top_m = 0;
    for (int k = 0, seen = 0; k < static_cast<int>(heights); ++k) {
      if (seen <= n / 10 && seen + cell[k] > n / 10) low_m = (k + 0.5) * p.level_bin_m;
      if (seen <= 9 * n / 10 && seen + cell[k] > 9 * n / 10) top_m = (k + 0.5) * p.level_bin_m;
      seen += cell[k];
    }
    // 2. a face: enough returns spread over most of a step's height
    const bool face = top_m - low_m >= 0.6 * p.min_step_m;
    if (!face) {
      open = false;
      continue;
    }
    // 3. one riser over adjacent columns (the sensor's noise spreads a face over a few)
    const double ground_m = (c + 0.5) * p.riser_bin_m;
    if (open) {
      risers.back().low_m = std::min(risers.back().low_m, low_m);
      risers.back().top_m = std::max(risers.back().top_m, top_m);
    } else {
      risers.push_back({ground_m, low_m, top_m});
    }
    open = true;
  }
  return risers;
}

// Stairs up by their risers, the jumps of the v-disparity map's step pattern (Figs. 5.8, 5.10):
// seen from afar a riser returns more than the tread above it, and the faces hide the valleys the
// level search needs. The first riser rises from the floor, each next one from the top of the
// last, a stair's going farther out and by the same rise.
Hazard RisersUp(const Levels& in, const HazardParams& p) {
  const std::vector<Riser> risers = FindRisers(in, p);
  for (std::size_t first = 0; first < risers.size(); ++first) {
    // 1. the first riser: from the floor band, one step high
    const Riser& r0 = risers[first];
    if (r0.low_m > p.floor_band_m + p.rise_tolerance_m || r0.top_m < p.min_step_m ||
        r0.top_m > p.max_step_m + p.floor_band_m)
      continue;
    // 2. the next ones: from the last top, a step higher, a going farther, rising alike
    int steps = 1;
    const Riser* last = &r0;
    for (std::size_t i = first + 1; i < risers.size(); ++i) {
      const Riser& r = risers[i];
      const double going = r.ground_m - last->ground_m, rise = r.top_m - last->top_m;
      if (going > p.max_going_m) break;
      if (going < p.min_going_m || std::abs(r.low_m - last->top_m) > p.rise_tolerance_m) continue;
      if (rise < p.min_step_m || rise > p.max_step_m) continue;
      if (std::abs(rise - r0.top_m) > p.rise_tolerance_m) continue;  // the floor's rise too
      ++steps, last = &r;
    }
    if (steps < 2) continue;
    Hazard h;
    h.kind = HazardKind::kStepUp;
    h.distance_m = r0.ground_m - 0.5 * p.riser_bin_m;  // the column's near side
    h.confidence = std::min(1.0, (steps + 1) / 3.0);
    return h;
  }
  return {};
}

}  // namespace

Hazard DetectHazard(const SensorFrame& frame, const GroundDetectionResult& ground,
                    const HazardParams& params, FloorProfile* profile) {
  // the returns in the gravity frame, the floor plane and the sector ahead; no plane, no floor to
  // follow
  if (ground.plane.verdict != PlaneVerdict::kAccepted) return {};
  thread_local Coordinates g;  // the frame's size again and again: kept, not filled anew
  g.Resize(frame.points.size());
  ToGravity(ground.R_gl_camera.cast<float>(), frame.points, g);
  const std::optional<Sector> sector = SectorOf(g, ground, params);
  if (!sector) return {};
  // 1. the floor profile along the heading (one pass over the returns), and where the floor ends
  const Profile measured = MeasureProfile(frame.intrinsics, g, *sector, params);
  if (profile) *profile = measured.counts;
  const Hazard end = FloorEnd(measured, params);
  // 2. stairs up: by their treads' levels, or by their risers
  Hazard steps = StepsUp(measured.levels, params);
  const Hazard risers = RisersUp(measured.levels, params);
  if (risers.Present() && (!steps.Present() || risers.distance_m < steps.distance_m))
    steps = risers;
  // the nearer of the two, if it is confident enough
  Hazard nearest = end;
  if (steps.Present() && (!end.Present() || steps.distance_m < end.distance_m)) nearest = steps;
  if (!(nearest.confidence >= params.min_confidence)) return {};
  // where it is, for the sound
  nearest.position_gl = sector->OnPlane(nearest.distance_m, nearest.bearing_deg);
  return nearest;
}

}  // namespace vwc::core
