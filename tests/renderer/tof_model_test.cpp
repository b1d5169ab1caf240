#include "renderer/tof_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "core/intrinsics.h"
#include "scenes/scene.h"

namespace vwc::renderer {
namespace {

using scenes::SemanticClass;

// The test's surface table, by object id.
constexpr std::uint16_t kGrey = 1;   // mid-grey wall, reflectivity 0.5
constexpr std::uint16_t kDark = 2;   // dark carpet, reflectivity 0.1 (scenes::BuiltinMaterials)
constexpr std::uint16_t kGlass = 3;  // specular
constexpr std::uint16_t kFloor = 4;
constexpr std::uint16_t kRamp = 5;
constexpr std::uint16_t kStairsDown = 6;

std::vector<Surface> TestSurfaces() {
  std::vector<Surface> s(7);
  s[kGrey] = {0.5, false, SemanticClass::kWall};
  s[kDark] = {0.1, false, SemanticClass::kFloor};
  s[kGlass] = {0.3, true, SemanticClass::kDoor};
  s[kFloor] = {0.35, false, SemanticClass::kFloor};
  s[kRamp] = {0.35, false, SemanticClass::kRamp};
  s[kStairsDown] = {0.35, false, SemanticClass::kStairsDown};
  return s;
}

// A profile with only the named effects of the noise model switched on (the effects of
// tof_effects_test.cpp off, mixed pixels mixed uniformly).
SensorProfile OnlyEffects(bool axial, bool dropout, bool flying) {
  SensorProfile p;  // Phab 2 Pro defaults
  p.noise.axial_noise = axial;
  p.noise.dropout = dropout;
  p.noise.flying_pixels = flying;
  p.noise.read_noise = p.noise.mixed_pixels = p.noise.multipath = false;
  p.noise.saturation = p.noise.phase_wrapping = p.noise.ambient_light = false;
  p.motion.enabled = p.pose.enabled = false;
  return p;
}

// An image where nothing is hit.
DepthImage Empty(const core::Intrinsics& K) {
  DepthImage d;
  d.width_px = K.width_px;
  d.height_px = K.height_px;
  const std::size_t n = static_cast<std::size_t>(K.width_px) * K.height_px;
  d.z_m.assign(n, std::numeric_limits<float>::quiet_NaN());
  d.cos_incidence.assign(n, 0.0f);
  d.object_id.assign(n, 0);
  return d;
}

// Columns [u0, u1) of rows [v0, v1) see object `id` at depth z with the given incidence.
void Fill(DepthImage& d, int u0, int u1, int v0, int v1, float z_m, float cos_incidence,
          std::uint16_t id) {
  for (int v = v0; v < v1; ++v)
    for (int u = u0; u < u1; ++u) {
      d.z_m[d.Index(u, v)] = z_m;
      d.cos_incidence[d.Index(u, v)] = cos_incidence;
      d.object_id[d.Index(u, v)] = id;
    }
}

// A fronto-parallel wall over the whole image.
DepthImage Wall(const core::Intrinsics& K, float z_m, float cos_incidence, std::uint16_t id) {
  DepthImage d = Empty(K);
  Fill(d, 0, K.width_px, 0, K.height_px, z_m, cos_incidence, id);
  return d;
}

// |PixelRay| of every pixel, row-major (range = z * |ray|).
const std::vector<double>& RayLengths() {
  static const std::vector<double> lengths = [] {
    const core::Intrinsics K;
    std::vector<double> l;
    for (int v = 0; v < K.height_px; ++v)
      for (int u = 0; u < K.width_px; ++u)
        l.push_back(core::PixelRay(K, Eigen::Vector2d(u, v)).norm());
    return l;
  }();
  return lengths;
}

// The model's amplitude at a pixel of a clean image.
// The model's amplitude of pixel i (tof_model.h), with the cos^n illumination falloff.
double PixelAmplitude(const DepthImage& d, std::size_t i, const std::vector<Surface>& s,
                      const ToFNoiseParams& noise) {
  const double falloff = std::pow(RayLengths()[i], -noise.illumination_falloff);
  return Amplitude(s[d.object_id[i]].reflectivity, d.cos_incidence[i], d.z_m[i] * RayLengths()[i]) *
         falloff;
}

double ReturnedFraction(const ToFOutput& out) {
  return static_cast<double>(out.points.size()) / out.truth.clean.PixelCount();
}

// Fraction returned over several frames, and what the model's P(return) predicts for them.
struct DropoutStats {
  double returned = 0;
  double predicted = 0;
};
DropoutStats Dropout(const ToFModel& model, const DepthImage& d, int frames) {
  DropoutStats s;
  for (int f = 0; f < frames; ++f) s.returned += ReturnedFraction(model.Apply(d, true, 7, f));
  for (std::size_t i = 0; i < d.PixelCount(); ++i)
    s.predicted += ReturnProbability(model.Profile().noise,
                                     PixelAmplitude(d, i, TestSurfaces(), model.Profile().noise));
  s.returned /= frames;
  s.predicted /= d.PixelCount();
  return s;
}

// --- the model's functions -------------------------------------------------------------------

// The defaults are the Phab 2 Pro's as calibrated against real ToF frames (issue 10 §0): on a
// white wall at 0.5 m within 2x of the Tango Asus Zenfone AR's 0.43-0.70 mm (same REAL3 chip
// family, data/tof README), and within pmd's datasheet bound of 1 % of the distance on
// mid-grey at 1-3 m.
TEST(ToFModel, DefaultSigmaLiesBetweenTheRealFramesAndTheDatasheet) {
  const ToFNoiseParams noise;
  const double wall_a = Amplitude(0.8, 1.0, 0.5);  // white_wall (scenes/scene.cpp), head on
  const double wall_sigma_m = AxialSigmaM(noise, EffectiveAmplitude(noise, wall_a, 0.8));
  EXPECT_GT(wall_sigma_m, 0.43e-3 / 2);
  EXPECT_LT(wall_sigma_m, 0.70e-3 * 2);
  for (double z_m : {1.0, 2.0, 3.0}) {
    const double a = Amplitude(0.5, 1.0, z_m);
    const double sigma_m = AxialSigmaM(noise, EffectiveAmplitude(noise, a, 0.5));
    EXPECT_LT(sigma_m / z_m, 0.01) << z_m;  // pmd: depth noise <= 1 % of the distance
  }
}

TEST(ToFModel, EquationsOfTheHeader) {
  const ToFNoiseParams noise;
  // a = reflectivity * cos / r^2
  EXPECT_DOUBLE_EQ(Amplitude(0.5, 0.5, 2.0), 0.0625);  // 0.5 * 0.5 / 4
  // sigma^2 = floor^2 + ref^2 * a_ref / a; at a_ref: sqrt(floor^2 + ref^2)
  EXPECT_DOUBLE_EQ(AxialSigmaM(noise, noise.sigma_ref_amplitude),
                   std::hypot(noise.sigma_floor_m, noise.sigma_ref_m));
  // the logistic is one half at a50 and logistic(1) one softness above it in ln(a)
  EXPECT_DOUBLE_EQ(ReturnProbability(noise, noise.dropout_amplitude), 0.5);
  const double a_up = noise.dropout_amplitude * std::exp(noise.dropout_softness);
  EXPECT_NEAR(ReturnProbability(noise, a_up), 1.0 / (1.0 + std::exp(-1.0)), 1e-12);
  // C = 1 - exp(-a / a_C): 1 - 1/e at a_C
  EXPECT_NEAR(Confidence(noise, noise.confidence_amplitude), 1.0 - std::exp(-1.0), 1e-12);
  // no light: no return, no confidence, unbounded noise
  EXPECT_EQ(ReturnProbability(noise, 0.0), 0.0);
  EXPECT_EQ(Confidence(noise, 0.0), 0.0);
  EXPECT_TRUE(std::isinf(AxialSigmaM(noise, 0.0)));
}

// --- noise statistics --------------------------------------------------------------------------

// Issue 2 §3: the empirical sigma of measured z at 1 m and 3 m within +-20 % of AxialSigmaM.
// Central pixels (|ray| < 1.01) over 10 frames: ~28k samples, so the estimate is within ~1 %.
TEST(ToFModel, EmpiricalSigmaMatchesTheModelAt1mAnd3m) {
  const core::Intrinsics K;
  const ToFModel model(OnlyEffects(true, false, false), TestSurfaces());
  for (float z_m : {1.0f, 3.0f}) {
    const DepthImage wall = Wall(K, z_m, 1.0f, kGrey);
    double sum = 0, sum2 = 0, within_1_sigma = 0, within_2_sigma = 0;
    int n = 0;
    const double sigma_m = AxialSigmaM(model.Profile().noise, Amplitude(0.5, 1.0, z_m));
    for (int frame = 0; frame < 10; ++frame) {
      const ToFOutput out = model.Apply(wall, true, 11, frame);
      for (std::size_t k = 0; k < out.points.size(); ++k) {
        const std::uint32_t i = out.truth.points[k].pixel;
        if (RayLengths()[i] > 1.01) continue;
        const double error_m = out.points[k].z_m - z_m;
        sum += error_m;
        sum2 += error_m * error_m;
        // in units of the pixel's own sigma: along the ray, seen in z
        const double pixel_sigma_m =
            AxialSigmaM(model.Profile().noise,
                        PixelAmplitude(wall, i, TestSurfaces(), model.Profile().noise)) /
            RayLengths()[i];
        within_1_sigma += std::abs(error_m) < pixel_sigma_m;
        within_2_sigma += std::abs(error_m) < 2 * pixel_sigma_m;
        ++n;
      }
    }
    ASSERT_GT(n, 20000);  // enough samples for a 1 % estimate
    const double mean_m = sum / n;
    const double empirical_sigma_m = std::sqrt(sum2 / n - mean_m * mean_m);
    EXPECT_NEAR(empirical_sigma_m, sigma_m, 0.2 * sigma_m) << z_m;   // issue 2 §3: +-20 %
    EXPECT_NEAR(empirical_sigma_m, sigma_m, 0.03 * sigma_m) << z_m;  // and in fact much closer
    EXPECT_NEAR(mean_m, 0.0, 5 * sigma_m / std::sqrt(n)) << z_m;     // unbiased (5 std errors)
    EXPECT_NEAR(within_1_sigma / n, 0.6827, 0.01) << z_m;  // Gaussian: 68.27 % within 1 sigma
    EXPECT_NEAR(within_2_sigma / n, 0.9545, 0.01) << z_m;  // and 95.45 % within 2 sigma
  }
}

// Over the whole image the noise is the model's sigma(a) along each pixel's ray: in z it is
// sigma(a) / |ray|. 10 frames x 38,528 pixels: the normalised spread is known to ~0.2 %.
TEST(ToFModel, AxialNoiseIsAlongTheRay) {
  const core::Intrinsics K;
  const ToFModel model(OnlyEffects(true, false, false), TestSurfaces());
  const DepthImage wall = Wall(K, 2.0f, 1.0f, kGrey);
  double sum2 = 0;
  int n = 0;
  for (int frame = 0; frame < 10; ++frame) {
    const ToFOutput out = model.Apply(wall, true, 12, frame);
    for (std::size_t k = 0; k < out.points.size(); ++k) {
      const std::uint32_t i = out.truth.points[k].pixel;
      const double range_error_m = (out.points[k].z_m - 2.0) * RayLengths()[i];
      const double sigma_m = AxialSigmaM(
          model.Profile().noise, PixelAmplitude(wall, i, TestSurfaces(), model.Profile().noise));
      sum2 += (range_error_m / sigma_m) * (range_error_m / sigma_m);
      ++n;
    }
  }
  EXPECT_EQ(n, 10 * 38528);                     // no dropout: every pixel of every frame
  EXPECT_NEAR(std::sqrt(sum2 / n), 1.0, 0.01);  // ~5 standard errors
}

// --- dropout -----------------------------------------------------------------------------------

// Dark, far and grazing surfaces return less (issue 2 §3); each population returns what the
// model's P(return) predicts. Over 4 frames of 38,528 pixels, the binomial spread is ~0.1 %.
TEST(ToFModel, DropoutRisesWithDarknessDistanceAndIncidence) {
  const core::Intrinsics K;
  const ToFModel model(OnlyEffects(false, true, false), TestSurfaces());
  const DropoutStats reference = Dropout(model, Wall(K, 2.5f, 1.0f, kGrey), 4);
  const DropoutStats dark = Dropout(model, Wall(K, 2.5f, 1.0f, kDark), 4);
  const DropoutStats far = Dropout(model, Wall(K, 3.5f, 1.0f, kGrey), 4);
  const DropoutStats grazing = Dropout(model, Wall(K, 2.5f, 0.2f, kGrey), 4);
  EXPECT_GT(reference.returned, dark.returned + 0.1);     // 0.5 vs 0.1 reflectivity
  EXPECT_GT(reference.returned, far.returned + 0.02);     // 2.5 m vs 3.5 m
  EXPECT_GT(reference.returned, grazing.returned + 0.1);  // cos 1 vs 0.2
  for (const DropoutStats& s : {reference, dark, far, grazing})
    EXPECT_NEAR(s.returned, s.predicted, 0.01);  // 10 binomial standard deviations
}

// A population at a50 returns half its pixels, one at a50 * e^(+-2 softness) logistic(+-2):
// the dropout is soft, not a threshold.
TEST(ToFModel, DropoutIsSoftAroundA50) {
  const core::Intrinsics K;
  SensorProfile profile = OnlyEffects(false, true, false);
  profile.noise.illumination_falloff = 0;  // a uniform amplitude over the whole image
  const ToFModel model(profile, TestSurfaces());
  const ToFNoiseParams& noise = model.Profile().noise;
  for (double x : {-2.0, 0.0, 2.0}) {
    // a wall whose amplitude is the same at every pixel: cos = a r^2 / reflectivity, at a depth
    // where that stays below 1 up to the corners (|ray| < 1.22)
    const double a = noise.dropout_amplitude * std::exp(x * noise.dropout_softness);
    const double z_m = std::min(3.5, 0.6 * std::sqrt(0.5 / a));
    DepthImage wall = Wall(K, static_cast<float>(z_m), 1.0f, kGrey);
    for (std::size_t i = 0; i < wall.PixelCount(); ++i) {
      const double range_m = z_m * RayLengths()[i];
      wall.cos_incidence[i] = static_cast<float>(a * range_m * range_m / 0.5);
    }
    const DropoutStats s = Dropout(model, wall, 4);
    const double logistic = 1.0 / (1.0 + std::exp(-x));  // 0.12, 0.5, 0.88
    EXPECT_NEAR(s.predicted, logistic, 1e-3) << x;       // the wall is built for this amplitude
    EXPECT_NEAR(s.returned, logistic, 0.01) << x;        // ~8 binomial standard deviations
  }
}

// --- range limits, specular holes, noise off
// -------------------------------------------------------

// §4.4.1: no valid reading below 0.2 m (overexposure); none beyond max_range_m (4 m).
TEST(ToFModel, NoReturnBelowMinRangeOrBeyondMaxRange) {
  const core::Intrinsics K;
  const ToFModel model(SensorProfile{}, TestSurfaces());
  for (bool noise_on : {false, true}) {
    EXPECT_TRUE(model.Apply(Wall(K, 0.15f, 1.0f, kGrey), noise_on, 1, 0).points.empty());
    EXPECT_TRUE(model.Apply(Wall(K, 4.5f, 1.0f, kGrey), noise_on, 1, 0).points.empty());
  }
  // just inside the limits every pixel returns (noise off: no dropout)
  EXPECT_EQ(model.Apply(Wall(K, 0.25f, 1.0f, kGrey), false, 1, 0).points.size(), 38528u);
  EXPECT_EQ(model.Apply(Wall(K, 3.9f, 1.0f, kGrey), false, 1, 0).points.size(), 38528u);
  // the limits apply to the measured depth: no point outside them even with noise
  const ToFOutput edge = model.Apply(Wall(K, 0.2f, 1.0f, kGrey), true, 1, 0);
  for (const core::PointXYZC& p : edge.points) EXPECT_GE(p.z_m, 0.2f);  // §4.4.1
  EXPECT_GT(edge.points.size(), 0u);                                    // about half is above 0.2 m
  // switched off, the near wall returns
  SensorProfile unlimited;
  unlimited.noise.range_limits = false;
  EXPECT_EQ(ToFModel(unlimited, TestSurfaces())
                .Apply(Wall(K, 0.15f, 1.0f, kGrey), false, 1, 0)
                .points.size(),
            38528u);  // every pixel of the 224 x 172 image
}

TEST(ToFModel, SpecularSurfacesGiveNoReturn) {
  const core::Intrinsics K;
  const DepthImage glass = Wall(K, 1.5f, 1.0f, kGlass);
  const ToFModel model(SensorProfile{}, TestSurfaces());
  EXPECT_TRUE(model.Apply(glass, false, 1, 0).points.empty());
  EXPECT_TRUE(model.Apply(glass, true, 1, 0).points.empty());
  SensorProfile no_holes;
  no_holes.noise.specular_holes = false;
  EXPECT_EQ(ToFModel(no_holes, TestSurfaces()).Apply(glass, false, 1, 0).points.size(), 38528u);
}

// A scene with every case: two surfaces with a step, glass, nothing, too near, too far.
DepthImage Mixed(const core::Intrinsics& K) {
  DepthImage d = Empty(K);                        // columns 0-19: nothing
  Fill(d, 20, 100, 0, 172, 1.5f, 0.9f, kGrey);    // a grey wall at 1.5 m
  Fill(d, 100, 180, 0, 172, 2.5f, 0.6f, kDark);   // a dark one behind it: a step of 1 m
  Fill(d, 180, 200, 0, 172, 2.0f, 1.0f, kGlass);  // glass
  Fill(d, 200, 224, 0, 86, 0.1f, 1.0f, kGrey);    // too near
  Fill(d, 200, 224, 86, 172, 6.0f, 1.0f, kGrey);  // too far
  return d;
}

// Noise off: the clean depth exactly, every non-specular pixel in range returns (issue 2 §3).
TEST(ToFModel, NoiseOffGivesExactDepthForEveryInRangePixel) {
  const core::Intrinsics K;
  const DepthImage clean = Mixed(K);
  const ToFOutput out = ToFModel(SensorProfile{}, TestSurfaces()).Apply(clean, false, 1, 0);
  EXPECT_EQ(out.points.size(), 160u * 172u);  // columns 20-179 of 172 rows: the two walls
  for (std::size_t k = 0; k < out.points.size(); ++k) {
    const std::uint32_t i = out.truth.points[k].pixel;
    EXPECT_NEAR(out.points[k].z_m, clean.z_m[i], 1e-6 * clean.z_m[i]);  // issue 2: 1e-6 relative
    EXPECT_FALSE(out.truth.points[k].flying);
  }
}

// --- flying pixels -----------------------------------------------------------------------------

// Only pixels next to a jump above flying_threshold_m mix, with depths between the two surfaces.
// Dropout and axial noise are off so that the mixed depth is seen alone.
TEST(ToFModel, FlyingPixelsOnlyAtDiscontinuitiesBetweenTheSurfaces) {
  const core::Intrinsics K;
  const ToFModel model(OnlyEffects(false, false, true), TestSurfaces());
  const DepthImage clean = Mixed(K);
  int flying_at_step = 0;
  for (int frame = 0; frame < 4; ++frame) {
    const ToFOutput out = model.Apply(clean, true, 3, frame);
    for (std::size_t k = 0; k < out.points.size(); ++k) {
      const PointTruth& t = out.truth.points[k];
      const int u = static_cast<int>(t.pixel) % K.width_px;
      const int v = static_cast<int>(t.pixel) / K.width_px;
      const float z_m = out.points[k].z_m;
      if (!t.flying) {
        EXPECT_EQ(z_m, clean.z_m[t.pixel]);  // clean depth away from edges
        continue;
      }
      EXPECT_EQ(t.object_id, clean.object_id[t.pixel]);  // the truth keeps the pixel's surface
      if (u == 99 || u == 100) {
        // the step from the grey wall (1.5 m) to the dark one (2.5 m)
        EXPECT_GE(z_m, 1.5f);
        EXPECT_LE(z_m, 2.5f);
        ++flying_at_step;
      } else {
        // the only other edge with light on both sides: too near (0.1 m) over too far (6 m),
        // mixed into the range limits
        EXPECT_TRUE(u >= 200 && (v == 85 || v == 86)) << u << ", " << v;
        EXPECT_GE(z_m, 0.2f);  // §4.4.1
        EXPECT_LE(z_m, 4.0f);  // max_range_m
      }
    }
  }
  // 2 columns x 172 rows x 4 frames = 1376 edge pixels, flying_probability of them mixed
  const double expected = 1376 * model.Profile().noise.flying_probability;
  EXPECT_NEAR(flying_at_step, expected, 100);  // binomial sd <= 19: over 5 sd
}

// A slope whose depth changes less than the threshold per pixel has no edge, and a neighbour
// that sends no light back (nothing hit, or glass) does not mix into a pixel.
TEST(ToFModel, NoFlyingPixelsOnSlopesOrNextToHoles) {
  const core::Intrinsics K;
  DepthImage slope = Empty(K);
  for (int u = 0; u < K.width_px; ++u)  // 0.01 m per column (threshold 0.15 m)
    Fill(slope, u, u + 1, 0, 172, 1.0f + 0.01f * u, 1.0f, kGrey);
  DepthImage holes = Empty(K);
  Fill(holes, 50, 100, 0, 172, 1.0f, 1.0f, kGrey);    // nothing on its left
  Fill(holes, 100, 150, 0, 172, 3.0f, 1.0f, kGlass);  // glass 2 m behind on its right
  const ToFModel model(OnlyEffects(false, false, true), TestSurfaces());
  for (const DepthImage& clean : {slope, holes})
    for (int frame = 0; frame < 4; ++frame)
      for (const PointTruth& t : model.Apply(clean, true, 5, frame).truth.points)
        EXPECT_FALSE(t.flying) << t.pixel;
}

// --- determinism ---------------------------------------------------------------------------------

bool SameBytes(const ToFOutput& a, const ToFOutput& b) {
  return a.points.size() == b.points.size() && a.truth.points.size() == b.truth.points.size() &&
         std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(core::PointXYZC)) ==
             0 &&
         std::equal(a.truth.points.begin(), a.truth.points.end(), b.truth.points.begin(),
                    [](const PointTruth& x, const PointTruth& y) {
                      return x.pixel == y.pixel && x.object_id == y.object_id &&
                             x.semantic == y.semantic && x.walkable == y.walkable &&
                             x.flying == y.flying;
                    });
}

// DESIGN.md: same inputs, same seed -> identical bytes; the seed and the frame change the noise.
TEST(ToFModel, DeterministicPerSeedAndFrame) {
  const core::Intrinsics K;
  const DepthImage clean = Mixed(K);
  const ToFModel model(SensorProfile{}, TestSurfaces());
  const ToFOutput a = model.Apply(clean, true, 42, 3);
  EXPECT_TRUE(SameBytes(a, model.Apply(clean, true, 42, 3)));
  EXPECT_TRUE(SameBytes(a, ToFModel(SensorProfile{}, TestSurfaces()).Apply(clean, true, 42, 3)));
  EXPECT_FALSE(SameBytes(a, model.Apply(clean, true, 43, 3)));  // another seed
  EXPECT_FALSE(SameBytes(a, model.Apply(clean, true, 42, 4)));  // another frame
}

// Points is Apply without the truth: the same points, byte for byte.
TEST(ToFModel, PointsWithoutTruthAreApplysPoints) {
  const core::Intrinsics K;
  const DepthImage clean = Mixed(K);
  const ToFModel model(SensorProfile{}, TestSurfaces());
  const std::vector<core::PointXYZC> points = model.Points(clean, true, 42, 3);
  const ToFOutput full = model.Apply(clean, true, 42, 3);
  ASSERT_EQ(points.size(), full.points.size());
  EXPECT_EQ(std::memcmp(points.data(), full.points.data(), points.size() * sizeof(points[0])), 0);
}

// --- the output contract
// ---------------------------------------------------------------------------

// PIPELINE.md input contract: finite points in front of the camera with C in [0, 1]; the truth
// parallel to them; each point on its pixel's ray (issue 2: reprojects within 0.01 px).
TEST(ToFModel, PointsAreValidAndReprojectOntoTheirTruthPixel) {
  const core::Intrinsics K;
  DepthImage clean = Mixed(K);
  Fill(clean, 0, 224, 150, 172, 1.2f, 0.4f, kFloor);  // a floor band under everything
  const std::vector<Surface> surfaces = TestSurfaces();
  const ToFModel model(SensorProfile{}, surfaces);
  const ToFOutput out = model.Apply(clean, true, 9, 1);
  ASSERT_EQ(out.truth.points.size(), out.points.size());
  ASSERT_GT(out.points.size(), 5000u);  // most of the grey wall (80 x 150 px, a = 0.2) returns
  double worst_px = 0;
  for (std::size_t k = 0; k < out.points.size(); ++k) {
    const core::PointXYZC& p = out.points[k];
    const PointTruth& t = out.truth.points[k];
    ASSERT_TRUE(std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.z_m));
    EXPECT_GT(p.z_m, 0.0f);
    EXPECT_GE(p.confidence, 0.0f);
    EXPECT_LE(p.confidence, 1.0f);
    ASSERT_LT(t.pixel, clean.PixelCount());
    EXPECT_EQ(t.object_id, clean.object_id[t.pixel]);
    EXPECT_EQ(t.semantic, surfaces[t.object_id].semantic);
    const auto pixel = core::Project(K, Eigen::Vector3d(p.x_m, p.y_m, p.z_m));
    ASSERT_TRUE(pixel.has_value());
    const Eigen::Vector2d expected(t.pixel % K.width_px, t.pixel / K.width_px);
    worst_px = std::max(worst_px, (*pixel - expected).norm());
  }
  EXPECT_LT(worst_px, 0.01);  // issue 2: within 0.01 px
  // the truth carries the clean image and the class of every pixel
  EXPECT_EQ(out.truth.clean.z_m.size(), clean.z_m.size());
  EXPECT_TRUE(std::equal(clean.object_id.begin(), clean.object_id.end(),
                         out.truth.clean.object_id.begin()));
  ASSERT_EQ(out.truth.semantic.size(), clean.PixelCount());
  for (std::size_t i = 0; i < clean.PixelCount(); ++i)
    EXPECT_EQ(out.truth.semantic[i],
              static_cast<std::uint8_t>(surfaces[clean.object_id[i]].semantic));
}

// The field of view dims towards its corners: a carries cos^n of the angle off the axis, on top
// of the 1 / range^2 (sensor_profile.h, illumination_falloff).
TEST(ToFModel, IlluminationFallsOffTowardsTheCorners) {
  const core::Intrinsics K;
  const ToFModel model(SensorProfile{}, TestSurfaces());
  const ToFOutput out = model.Apply(Wall(K, 1.0f, 1.0f, kGrey), false, 1, 0);
  const double c_a = model.Profile().noise.confidence_amplitude;
  auto amplitude_at = [&](std::size_t pixel) {
    for (std::size_t k = 0; k < out.points.size(); ++k)
      if (out.truth.points[k].pixel == pixel)
        return -c_a * std::log(1.0 - out.points[k].confidence);
    return 0.0;
  };
  const std::size_t centre = 86 * 224 + 112, corner = 0;  // near (cx, cy), and pixel (0, 0)
  const double n = model.Profile().noise.illumination_falloff;
  // fronto-parallel wall: range = |ray| z, so a ~ |ray|^-2 |ray|^-n
  const double expected = std::pow(RayLengths()[centre] / RayLengths()[corner], 2 + n);
  EXPECT_NEAR(amplitude_at(corner) / amplitude_at(centre), expected, 0.02 * expected);
}

// Confidence follows the amplitude: C = 1 - exp(-a / confidence_amplitude).
TEST(ToFModel, ConfidenceFollowsTheAmplitude) {
  const core::Intrinsics K;
  const ToFModel model(SensorProfile{}, TestSurfaces());
  const DepthImage clean = Wall(K, 2.0f, 0.5f, kGrey);
  const ToFOutput out = model.Apply(clean, false, 1, 0);
  for (std::size_t k = 0; k < out.points.size(); k += 97) {
    const double a =
        PixelAmplitude(clean, out.truth.points[k].pixel, TestSurfaces(), model.Profile().noise);
    EXPECT_NEAR(out.points[k].confidence, Confidence(model.Profile().noise, a), 1e-4);  // header
  }
  const float near_c = model.Apply(Wall(K, 1.0f, 1.0f, kGrey), false, 1, 0).points[0].confidence;
  const float far_c = model.Apply(Wall(K, 3.0f, 1.0f, kGrey), false, 1, 0).points[0].confidence;
  EXPECT_GT(near_c, far_c);  // brighter is more confident
}

// scenes::IsWalkable: the floor and ramps are walkable, steps are not.
TEST(ToFModel, WalkableIsFloorOrRamp) {
  const core::Intrinsics K;
  DepthImage clean = Empty(K);
  Fill(clean, 0, 56, 0, 172, 1.0f, 1.0f, kFloor);
  Fill(clean, 56, 112, 0, 172, 1.0f, 1.0f, kRamp);
  Fill(clean, 112, 168, 0, 172, 1.0f, 1.0f, kStairsDown);
  Fill(clean, 168, 224, 0, 172, 1.0f, 1.0f, kGrey);
  const ToFOutput out = ToFModel(SensorProfile{}, TestSurfaces()).Apply(clean, false, 1, 0);
  ASSERT_EQ(out.points.size(), 38528u);  // noise off: every pixel
  for (const PointTruth& t : out.truth.points) {
    const bool floor_or_ramp =
        t.semantic == SemanticClass::kFloor || t.semantic == SemanticClass::kRamp;
    EXPECT_EQ(t.walkable, floor_or_ramp) << static_cast<int>(t.semantic);
  }
}

// --- construction ------------------------------------------------------------------------------

TEST(ToFModel, SurfaceTableFromTheSceneMaterials) {
  scenes::Scene scene;
  scene.materials = {{"white_wall", 0.8, false}, {"glass", 0.0, true}};
  scene.objects.resize(2);
  scene.objects[0].id = 1;
  scene.objects[0].semantic = SemanticClass::kWall;
  scene.objects[0].material = 0;
  scene.objects[1].id = 3;  // id 2 unused
  scene.objects[1].semantic = SemanticClass::kDoor;
  scene.objects[1].material = 1;
  const std::vector<Surface> table = SurfaceTable(scene);
  ASSERT_EQ(table.size(), 4u);  // ids 0..3
  EXPECT_EQ(table[0].semantic, SemanticClass::kNone);
  EXPECT_EQ(table[2].semantic, SemanticClass::kNone);
  EXPECT_EQ(table[2].reflectivity, 0.0);
  EXPECT_EQ(table[1].reflectivity, 0.8);  // white_wall
  EXPECT_EQ(table[1].semantic, SemanticClass::kWall);
  EXPECT_TRUE(table[3].specular);  // glass
  EXPECT_EQ(table[3].semantic, SemanticClass::kDoor);
  scene.objects[1].material = 2;  // no such material
  EXPECT_THROW(SurfaceTable(scene), std::invalid_argument);
}

TEST(ToFModel, RejectsImpossibleParametersAndImages) {
  SensorProfile bad;
  bad.noise.dropout_softness = 0;
  EXPECT_THROW(ToFModel(bad, TestSurfaces()), std::invalid_argument);
  bad = SensorProfile{};
  bad.max_range_m = 0.1;  // below min_range_m
  EXPECT_THROW(ToFModel(bad, TestSurfaces()), std::invalid_argument);
  const ToFModel model(SensorProfile{}, TestSurfaces());
  core::Intrinsics small;
  small.width_px = 10;
  EXPECT_THROW(model.Apply(Empty(small), true, 1, 0), std::invalid_argument);
  EXPECT_THROW(model.Apply(Wall(core::Intrinsics{}, 1.0f, 1.0f, 7), true, 1, 0),
               std::invalid_argument);  // id 7 is beyond the table
}

}  // namespace
}  // namespace vwc::renderer
