// The ToF error sources of issue 10 §1 (renderer/tof_model.h): read and background noise,
// ambient light, saturation, phase wrapping, amplitude-weighted mixed pixels, multipath and
// motion, each against the answer its equation predicts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/intrinsics.h"
#include "renderer/multipath.h"
#include "renderer/tof_model.h"

namespace vwc::renderer {
namespace {

using scenes::SemanticClass;

constexpr std::uint16_t kGrey = 1;   // reflectivity 0.5
constexpr std::uint16_t kWhite = 2;  // reflectivity 0.8 (scenes' white_wall)
constexpr std::uint16_t kDark = 3;   // reflectivity 0.1
constexpr std::uint16_t kFloor = 4;  // reflectivity 0.35, walkable

std::vector<Surface> Surfaces() {
  std::vector<Surface> s(5);
  s[kGrey] = {0.5, false, SemanticClass::kWall};
  s[kWhite] = {0.8, false, SemanticClass::kWall};
  s[kDark] = {0.1, false, SemanticClass::kWall};
  s[kFloor] = {0.35, false, SemanticClass::kFloor};
  return s;
}

// A profile with every effect off: each test turns on what it checks.
SensorProfile NoEffects() {
  SensorProfile p;
  ToFNoiseParams& n = p.noise;
  n.axial_noise = n.read_noise = n.dropout = n.flying_pixels = n.mixed_pixels = false;
  n.multipath = n.saturation = n.phase_wrapping = n.ambient_light = false;
  p.motion.enabled = false;
  p.pose.enabled = false;
  return p;
}

DepthImage Empty(const core::Intrinsics& K) {
  DepthImage d(K.width_px, K.height_px);
  std::fill(d.z_m.begin(), d.z_m.end(), std::numeric_limits<float>::quiet_NaN());
  return d;
}

// Columns [u0, u1) of every row see object `id` at depth z, head on.
void FillColumns(DepthImage& d, int u0, int u1, float z_m, std::uint16_t id) {
  for (int v = 0; v < d.height_px; ++v)
    for (int u = u0; u < u1; ++u) {
      const std::size_t i = d.Index(u, v);
      d.z_m[i] = z_m, d.cos_incidence[i] = 1.0f, d.object_id[i] = id;
    }
}

DepthImage Wall(const core::Intrinsics& K, float z_m, std::uint16_t id) {
  DepthImage d = Empty(K);
  FillColumns(d, 0, K.width_px, z_m, id);
  return d;
}

// Per pixel the measured range of a returned point, and the clean one.
struct RangePair {
  std::uint32_t pixel = 0;
  double measured_m = 0, clean_m = 0;
};
std::vector<RangePair> Ranges(const ToFOutput& out, const core::Intrinsics& K) {
  std::vector<RangePair> r;
  for (std::size_t k = 0; k < out.points.size(); ++k) {
    const core::PointXYZC& p = out.points[k];
    const std::uint32_t i = out.truth.points[k].pixel;
    const Eigen::Vector2d uv(i % K.width_px, i / K.width_px);
    const double ray_m = core::PixelRay(K, uv).norm();
    r.push_back({i, std::sqrt(p.x_m * p.x_m + p.y_m * p.y_m + p.z_m * p.z_m),
                 out.truth.clean.z_m[i] * ray_m});
  }
  return r;
}

// --- read and background noise ----------------------------------------------------------------

// sigma = sqrt(sigma_floor^2 + sigma_ref^2 a_ref / a_eff), a_eff = a / (1 + (a_read + b) / a):
// ~ a^-1/2 (~ r) where the signal dominates, ~ a^-1 (~ r^2) where the read noise does.
TEST(ToFReadNoise, SigmaGrowsLikeRAtHighSignalAndLikeRSquaredAtLowSignal) {
  ToFNoiseParams n;
  n.sigma_floor_m = 0;
  n.read_noise_amplitude = 0.02;
  auto sigma = [&](double a) { return AxialSigmaM(n, EffectiveAmplitude(n, a, 0.5)); };
  // a = 100 a_read: quartering a doubles sigma (shot noise; within the 1 % read-noise share)
  EXPECT_NEAR(sigma(0.5) / sigma(2.0), 2.0, 0.03);
  // a = a_read / 100: quartering a quadruples it (read noise)
  EXPECT_NEAR(sigma(0.0002 / 4) / sigma(0.0002), 4.0, 0.03);
  // read noise off: sqrt(a_ref / a) times sigma_ref exactly
  n.read_noise = false;
  EXPECT_DOUBLE_EQ(AxialSigmaM(n, EffectiveAmplitude(n, 0.125, 0.5)),
                   n.sigma_ref_m * std::sqrt(n.sigma_ref_amplitude / 0.125));
}

// The empirical sigma of a dark wall far away follows the read-noise formula (within 10 %, the
// sampling error of ~38 000 points being < 1 %).
TEST(ToFReadNoise, EmpiricalSigmaOfADarkFarWallMatchesTheFormula) {
  SensorProfile p = NoEffects();
  p.noise.axial_noise = p.noise.read_noise = true;
  p.max_range_m = 10;
  const ToFModel model(p, Surfaces());
  const DepthImage wall = Wall(p.intrinsics, 3.0f, kDark);
  const ToFOutput out = model.Apply(wall, true, 3, 0);
  // the centre columns only: the illumination there is within 1 % of the axis's
  double sum = 0, sum2 = 0;
  int count = 0;
  for (const RangePair& r : Ranges(out, p.intrinsics)) {
    const int u = static_cast<int>(r.pixel % p.intrinsics.width_px);
    const int v = static_cast<int>(r.pixel / p.intrinsics.width_px);
    if (std::abs(u - 112) > 10 || std::abs(v - 86) > 10) continue;
    const double e = r.measured_m - r.clean_m;
    sum += e, sum2 += e * e, ++count;
  }
  const double sigma_m = std::sqrt(sum2 / count - (sum / count) * (sum / count));
  const double a = Amplitude(0.1, 1.0, 3.0);  // on the axis
  const double expected_m = AxialSigmaM(p.noise, EffectiveAmplitude(p.noise, a, 0.1));
  EXPECT_NEAR(sigma_m, expected_m, 0.1 * expected_m);
}

// --- ambient light ----------------------------------------------------------------------------

// Sunlight adds shot noise (b = reflectivity * klux * per_klux) and so cuts the range: fewer
// returns through the confidence filter.
TEST(ToFAmbient, SunlightRaisesSigmaAndDropsReturns) {
  SensorProfile p = NoEffects();
  p.noise.axial_noise = p.noise.dropout = p.noise.ambient_light = true;
  const DepthImage wall = Wall(p.intrinsics, 2.0f, kGrey);
  const ToFModel indoor(p, Surfaces());
  p.noise.ambient_klux = 10;  // a sunlit room
  const ToFModel sunlit(p, Surfaces());
  const std::size_t indoor_points = indoor.Apply(wall, true, 1, 0).points.size();
  const std::size_t sunlit_points = sunlit.Apply(wall, true, 1, 0).points.size();
  EXPECT_LT(sunlit_points, indoor_points / 2);
  // a = 0.5 / 4 on the axis, b = 0.5 * 10 * 0.5: a_eff = a / (1 + b / a), sigma ~ a_eff^-1/2
  const double a = 0.125, b = 0.5 * 10 * p.noise.ambient_amplitude_per_klux;
  EXPECT_DOUBLE_EQ(EffectiveAmplitude(p.noise, a, 0.5), a / (1 + b / a));
}

// --- saturation -------------------------------------------------------------------------------

// A close, bright patch saturates: a + b > saturation_amplitude gives no return.
TEST(ToFSaturation, ACloseWhitePatchIsInvalid) {
  SensorProfile p = NoEffects();
  p.noise.saturation = true;
  p.noise.saturation_amplitude = 2.5;  // a test threshold: white (0.8) saturates within 0.57 m
  const ToFModel model(p, Surfaces());
  // left half white at 0.3 m (a = 0.8 / 0.09 = 8.9 on the axis, >= 3.1 in the corners, where
  // the cos^4 falloff and 1 / |ray|^2 take 0.35 of it), right half at 0.6 m (<= 2.2)
  DepthImage d = Empty(p.intrinsics);
  FillColumns(d, 0, 112, 0.3f, kWhite);
  FillColumns(d, 112, 224, 0.6f, kWhite);
  const ToFOutput out = model.Apply(d, true, 1, 0);
  ASSERT_FALSE(out.points.empty());
  for (const PointTruth& t : out.truth.points) EXPECT_GE(t.pixel % 224, 112u);
  // without saturation both halves return
  p.noise.saturation = false;
  EXPECT_EQ(ToFModel(p, Surfaces()).Apply(d, true, 1, 0).points.size(), d.PixelCount());
}

// Ambient light fills the pixel too: 100 klux on white adds b = 0.8 * 100 * 0.5 = 40.
TEST(ToFSaturation, SunlightSaturatesAWhiteWall) {
  SensorProfile p = NoEffects();
  p.noise.saturation = p.noise.ambient_light = true;
  p.noise.ambient_klux = 100;
  const DepthImage wall = Wall(p.intrinsics, 1.0f, kWhite);
  EXPECT_TRUE(ToFModel(p, Surfaces()).Apply(wall, true, 1, 0).points.empty());
}

// --- phase wrapping ---------------------------------------------------------------------------

// A range beyond the unambiguous range U comes back at r - U floor(r / U).
TEST(ToFPhaseWrapping, AWrappedDepthLandsWhereThePhaseSays) {
  SensorProfile p = NoEffects();
  p.noise.phase_wrapping = true;
  p.noise.unambiguous_range_m = 1.87;  // 80.32 MHz alone: c / (2 f)
  p.max_range_m = 10;
  const ToFModel model(p, Surfaces());
  const ToFOutput out = model.Apply(Wall(p.intrinsics, 4.5f, kGrey), true, 1, 0);
  ASSERT_EQ(out.points.size(), out.truth.clean.PixelCount());
  for (const RangePair& r : Ranges(out, p.intrinsics)) {
    const double wrapped_m = r.clean_m - 1.87 * std::floor(r.clean_m / 1.87);
    ASSERT_NEAR(r.measured_m, wrapped_m, 2e-5);  // float arithmetic at ~5 m
  }
  // within the unambiguous range nothing moves
  p.noise.unambiguous_range_m = 7.46;
  const ToFOutput near = ToFModel(p, Surfaces()).Apply(Wall(p.intrinsics, 4.5f, kGrey), true, 1, 0);
  for (const RangePair& r : Ranges(near, p.intrinsics)) ASSERT_NEAR(r.measured_m, r.clean_m, 2e-5);
}

// --- mixed pixels -----------------------------------------------------------------------------

// At an edge between a bright near and a dark far surface the phasor sum lies between the two
// and nearer the bright one: the mean mixed depth is below the uniform mix's midpoint.
TEST(ToFMixedPixels, PhasorSumLeansToTheBrighterSurface) {
  SensorProfile p = NoEffects();
  p.noise.flying_pixels = true;
  p.noise.flying_probability = 1;
  DepthImage d = Empty(p.intrinsics);
  FillColumns(d, 0, 112, 1.0f, kWhite);   // a = 0.8 head on at 1 m
  FillColumns(d, 112, 224, 1.3f, kDark);  // a = 0.1 / 1.69
  auto mean_mixed_z = [&](bool phasor) {
    p.noise.mixed_pixels = phasor;
    const ToFOutput out = ToFModel(p, Surfaces()).Apply(d, true, 5, 0);
    double sum = 0;
    int count = 0;
    for (std::size_t k = 0; k < out.points.size(); ++k)
      if (out.truth.points[k].flying) {
        // between the two surfaces: the phase difference of 0.3 m is 0.16 turns, under a half
        EXPECT_GE(out.points[k].z_m, 1.0f - 1e-5f);
        EXPECT_LE(out.points[k].z_m, 1.3f + 1e-5f);
        sum += out.points[k].z_m, ++count;
      }
    EXPECT_GT(count, 0);
    return sum / count;
  };
  const double uniform_z = mean_mixed_z(false), phasor_z = mean_mixed_z(true);
  EXPECT_NEAR(uniform_z, 1.15, 0.02);  // w uniform: the midpoint on average (2 x 172 pixels)
  EXPECT_LT(phasor_z, uniform_z - 0.03);
}

// --- multipath --------------------------------------------------------------------------------

// A camera height_m above a floor, looking level at a wall ahead (depth-camera frame: y down).
DepthImage Corner(const core::Intrinsics& K, double height_m, double wall_z_m) {
  DepthImage d = Empty(K);
  for (int v = 0; v < K.height_px; ++v)
    for (int u = 0; u < K.width_px; ++u) {
      const Eigen::Vector3d ray = core::PixelRay(K, Eigen::Vector2d(u, v));
      const double floor_z = ray.y() > 0 ? height_m / ray.y() : 1e9;  // depth along the axis
      const bool floor = floor_z < wall_z_m;
      const std::size_t i = d.Index(u, v);
      d.z_m[i] = static_cast<float>(floor ? floor_z : wall_z_m);
      const Eigen::Vector3d normal = floor ? Eigen::Vector3d(0, -1, 0) : Eigen::Vector3d(0, 0, -1);
      d.cos_incidence[i] = static_cast<float>(std::abs(ray.normalized().dot(normal)));
      d.object_id[i] = floor ? kFloor : kWhite;
    }
  return d;
}

// The indirect light travels farther: near the corner the floor reads long, more so the nearer
// the wall (Fuchs 2010: concave corners are measured rounded, away from the camera); far from
// the wall the floor gets less (the wall's light falls off as 1/d^2).
TEST(ToFMultipath, TheFloorReadsLongerTowardsTheWall) {
  SensorProfile p = NoEffects();
  p.noise.multipath = true;
  // 0.5 m above the floor, which the lowest rows (y = 0.4 at v = 172) see from 1.25 m, to the
  // wall at 3 m
  const DepthImage d = Corner(p.intrinsics, 0.5, 3.0);
  const ToFOutput out = ToFModel(p, Surfaces()).Apply(d, true, 1, 0);
  // the floor's range shift by the floor point's distance to the wall
  double near_sum = 0, far_sum = 0;
  int near_count = 0, far_count = 0;
  for (const RangePair& r : Ranges(out, p.intrinsics)) {
    if (out.truth.clean.object_id[r.pixel] != kFloor) continue;
    const double to_wall_m = 3.0 - out.truth.clean.z_m[r.pixel];
    const double shift_m = r.measured_m - r.clean_m;
    // at the corner the extra path r_Q + d - r_P is short (under a quarter of the 3.73 m
    // modulation wavelength): the late phasor pulls the range long. Far from the wall it can
    // be over half a wavelength and pull short, which real cameras do too.
    if (to_wall_m < 0.3) {
      EXPECT_GT(shift_m, 0);
      near_sum += shift_m, ++near_count;
    }
    if (to_wall_m > 1.2) far_sum += shift_m, ++far_count;
  }
  ASSERT_GT(near_count, 0);
  ASSERT_GT(far_count, 0);
  EXPECT_GT(near_sum / near_count, 0.003);  // millimetres to centimetres at the corner
  EXPECT_GT(near_sum / near_count, 2 * std::abs(far_sum / far_count));
  // multipath off: every range exact
  p.noise.multipath = false;
  for (const RangePair& r : Ranges(ToFModel(p, Surfaces()).Apply(d, true, 1, 0), p.intrinsics))
    ASSERT_NEAR(r.measured_m, r.clean_m, 1e-5);
}

// A single plane sends no light onto itself: every sender lies in the receiver's plane, so
// cos(a_Q) = 0 and the shift is zero (up to the normals' float error).
TEST(ToFMultipath, AFlatWallAloneHasNoMultipath) {
  SensorProfile p = NoEffects();
  p.noise.multipath = true;
  const ToFOutput out = ToFModel(p, Surfaces()).Apply(Wall(p.intrinsics, 1.5f, kWhite), true, 1, 0);
  for (const RangePair& r : Ranges(out, p.intrinsics)) ASSERT_NEAR(r.measured_m, r.clean_m, 1e-5);
}

TEST(SinCosTurns, MatchesTheLibraryWithin2e6) {
  for (float t = -3.0f; t <= 3.0f; t += 0.001f) {
    float s = 0, c = 0;
    SinCosTurns(t, s, c);
    ASSERT_NEAR(s, std::sin(2 * M_PI * t), 2e-6) << t;  // the series 5e-7, float rounding
    ASSERT_NEAR(c, std::cos(2 * M_PI * t), 2e-6) << t;
  }
}

// --- motion -----------------------------------------------------------------------------------

// A static exposure changes nothing; an edge that moves during it gives the pixels it crossed a
// mixed depth between the two surfaces (flagged flying), and leaves the others alone.
TEST(ToFMotion, PixelsCrossedByAMovingEdgeGetMixedDepths) {
  SensorProfile p = NoEffects();
  p.motion.enabled = true;
  const ToFModel model(p, Surfaces());
  DepthImage early = Empty(p.intrinsics), late = Empty(p.intrinsics);
  FillColumns(early, 0, 100, 1.0f, kWhite), FillColumns(early, 100, 224, 1.5f, kGrey);
  FillColumns(late, 0, 104, 1.0f, kWhite), FillColumns(late, 104, 224, 1.5f, kGrey);
  // the same image at both ends: the depth of no motion (to float rounding)
  const ToFOutput still = model.Apply(early, true, 1, 0, {&early, {}});
  const ToFOutput none = model.Apply(early, true, 1, 0);
  ASSERT_EQ(still.points.size(), none.points.size());
  for (std::size_t k = 0; k < still.points.size(); ++k)
    ASSERT_NEAR(still.points[k].z_m, none.points[k].z_m, 1e-6);
  // the edge moved 4 columns: those columns mix, the rest keep their depth
  const ToFOutput moved = model.Apply(early, true, 1, 0, {&late, {}});
  for (std::size_t k = 0; k < moved.points.size(); ++k) {
    const int u = static_cast<int>(moved.truth.points[k].pixel % 224);
    const bool crossed = u >= 100 && u < 104;
    EXPECT_EQ(moved.truth.points[k].flying, crossed) << u;
    if (crossed) {
      // half the raw images see the white surface, half the grey: between, nearer the white
      EXPECT_GT(moved.points[k].z_m, 1.0f);
      EXPECT_LT(moved.points[k].z_m, 1.25f);
    } else {
      EXPECT_NEAR(moved.points[k].z_m, none.points[k].z_m, 1e-6);
    }
  }
}

// --- the effects by name ----------------------------------------------------------------------

TEST(SensorEffects, EachNameSwitchesOneEffectOff) {
  SensorProfile all = Phab2ProProfile();
  all.noise.multipath = all.motion.enabled = all.pose.enabled = true;
  for (const std::string& name : SensorEffectNames()) {
    const SensorProfile off = WithoutEffect(all, name);
    // exactly one switch differs
    const ToFNoiseParams& a = all.noise;
    const ToFNoiseParams& b = off.noise;
    const int differ = (a.axial_noise != b.axial_noise) + (a.read_noise != b.read_noise) +
                       (a.dropout != b.dropout) + (a.flying_pixels != b.flying_pixels) +
                       (a.mixed_pixels != b.mixed_pixels) + (a.multipath != b.multipath) +
                       (a.saturation != b.saturation) + (a.phase_wrapping != b.phase_wrapping) +
                       (a.ambient_light != b.ambient_light) + (a.range_limits != b.range_limits) +
                       (a.specular_holes != b.specular_holes) +
                       (all.motion.enabled != off.motion.enabled) +
                       (all.pose.enabled != off.pose.enabled);
    EXPECT_EQ(differ, 1) << name;
  }
  EXPECT_THROW(WithoutEffect(all, "lens_flare"), std::invalid_argument);
}

// An effect acts when it is switched on; ambient light also needs some ambient (phab2pro has
// 0 klux, realistic.yaml 0.1).
TEST(SensorEffects, ActiveWhenOnAndWithSomethingToActOn) {
  SensorProfile p = Phab2ProProfile();
  EXPECT_TRUE(EffectActive(p, "dropout"));
  EXPECT_FALSE(EffectActive(p, "multipath"));      // off in phab2pro
  EXPECT_FALSE(EffectActive(p, "ambient_light"));  // on, at 0 klux
  p.noise.ambient_klux = 0.1;
  EXPECT_TRUE(EffectActive(p, "ambient_light"));
  EXPECT_FALSE(EffectActive(WithoutEffect(p, "ambient_light"), "ambient_light"));
  EXPECT_THROW(EffectActive(p, "lens_flare"), std::invalid_argument);
}

}  // namespace
}  // namespace vwc::renderer
