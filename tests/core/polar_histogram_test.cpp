// The Conservative Polar Histogram (§3.3.1, §4.4.2, PIPELINE.md "Conservative Polar Histogram")
// on hand-placed points of the translated OpenGL world frame (x right, y up, z towards the
// viewer: straight ahead is -z).
#include "core/polar_histogram.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

#include "core/units.h"

namespace vwc::core {
namespace {

// A point on the ground at CPH angle beta (atan2(z, x)) and range r, at height y.
Eigen::Vector3f PointAt(double beta_deg, double r_m, double y_m = 0.0) {
  return {static_cast<float>(r_m * std::cos(beta_deg * kDegToRad)), static_cast<float>(y_m),
          static_cast<float>(r_m * std::sin(beta_deg * kDegToRad))};
}

std::vector<Eigen::Vector3f> Copies(const Eigen::Vector3f& p, int n) {
  return std::vector<Eigen::Vector3f>(static_cast<std::size_t>(n), p);
}

void Append(std::vector<Eigen::Vector3f>& to, const std::vector<Eigen::Vector3f>& more) {
  to.insert(to.end(), more.begin(), more.end());
}

std::uint64_t Total(const std::vector<std::uint32_t>& counts) {
  return std::accumulate(counts.begin(), counts.end(), std::uint64_t{0});
}

const PolarHistogramParams kThesis;  // 72 x 256, f * B = 0.2, min_count 3

TEST(PolarHistogramSector, StraightAheadIsBin54) {
  // -z is beta = atan2(-1, 0) = 270 deg, k = floor(270 / 5) = 54, on the boundary: floor keeps it
  EXPECT_EQ(SectorOf({0, 0, -1}, kThesis), 54);
  // y is dropped by the projection to the ground (§3.3.1)
  EXPECT_EQ(SectorOf({0, -1.2f, -3}, kThesis), 54);
}

TEST(PolarHistogramSector, PlusXIsBin0) {
  // +x is beta = 0 deg
  EXPECT_EQ(SectorOf({1, 0, 0}, kThesis), 0);
  // +z (towards the viewer, behind) is 90 deg, -x is 180 deg: k = 18, 36
  EXPECT_EQ(SectorOf({0, 0, 1}, kThesis), 18);
  EXPECT_EQ(SectorOf({-1, 0, 0}, kThesis), 36);
}

TEST(PolarHistogramSector, FortyFiveDegreesIsBin9) {
  // beta = 45 deg, k = floor(45 / 5) = 9; and the other diagonals 135, 225, 315 deg: 27, 45, 63
  EXPECT_EQ(SectorOf({1, 0, 1}, kThesis), 9);
  EXPECT_EQ(SectorOf({-1, 0, 1}, kThesis), 27);
  EXPECT_EQ(SectorOf({-1, 0, -1}, kThesis), 45);
  EXPECT_EQ(SectorOf({1, 0, -1}, kThesis), 63);
  // the middle of bin 9 at 47.5 deg
  EXPECT_EQ(SectorOf(PointAt(47.5, 2.0), kThesis), 9);
}

TEST(PolarHistogramSector, WrapsAtZeroAndThreeSixty) {
  // just below 0 deg is just below 360 deg: the last bin, 71
  EXPECT_EQ(SectorOf({1, 0, -1e-4f}, kThesis), 71);
  // so close below that a float atan2 rounds to 360.0 (k would be 72): still 71
  EXPECT_EQ(SectorOf({1, 0, -1e-7f}, kThesis), 71);
  // just above 0 deg: bin 0
  EXPECT_EQ(SectorOf({1, 0, 1e-4f}, kThesis), 0);
  EXPECT_EQ(SectorOf({1, 0, 1e-7f}, kThesis), 0);
}

TEST(PolarHistogramSector, OriginIsBin0) {
  // no direction: atan2(0, 0) = 0
  EXPECT_EQ(SectorOf({0, 1, 0}, kThesis), 0);
}

TEST(PolarHistogramSector, AgreesWithAtan2AwayFromTheBoundaries) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> coordinate(-10.0f, 10.0f);
  int compared = 0;
  for (int n = 0; n < 20000; ++n) {
    const Eigen::Vector3f p(coordinate(rng), 0, coordinate(rng));
    // the definition: floor(beta / 5), beta = atan2(z, x) in [0, 360), in double precision
    double beta = std::atan2(static_cast<double>(p.z()), static_cast<double>(p.x())) / kDegToRad;
    if (beta < 0) beta += 360.0;
    // points within 1e-3 deg of a boundary may round either way
    const double to_boundary = std::abs(beta / 5.0 - std::round(beta / 5.0)) * 5.0;
    if (to_boundary < 1e-3) continue;
    ++compared;
    ASSERT_EQ(SectorOf(p, kThesis), static_cast<int>(std::floor(beta / 5.0)))
        << p.transpose() << " beta " << beta;
  }
  EXPECT_GT(compared, 19900);  // almost none of the random points is that close to a boundary
}

TEST(PolarHistogramDisparity, IndexOfKnownRanges) {
  // Eq. 3.3: i = floor(clamp(0.2 / r, 0, 1) * 255) = floor(51 / r) for r >= 0.2 m
  EXPECT_EQ(DisparityIndexOfRange(1.0, kThesis), 51);   // 51 / 1
  EXPECT_EQ(DisparityIndexOfRange(2.0, kThesis), 25);   // 51 / 2 = 25.5
  EXPECT_EQ(DisparityIndexOfRange(0.7, kThesis), 72);   // 51 / 0.7 = 72.86
  EXPECT_EQ(DisparityIndexOfRange(10.0, kThesis), 5);   // 51 / 10 = 5.1
  EXPECT_EQ(DisparityIndexOfRange(0.2, kThesis), 255);  // the 0.2 m limit (§3.3.1): d = 1
  // closer than 0.2 m is clamped to d = 1 (Listing 4.4), as is r = 0 (d = inf)
  EXPECT_EQ(DisparityIndexOfRange(0.1, kThesis), 255);
  EXPECT_EQ(DisparityIndexOfRange(0.0, kThesis), 255);
  // beyond 51 m: index 0 (51 / 100 = 0.51)
  EXPECT_EQ(DisparityIndexOfRange(100.0, kThesis), 0);
  // no range
  EXPECT_EQ(DisparityIndexOfRange(std::numeric_limits<double>::quiet_NaN(), kThesis), -1);
}

TEST(PolarHistogram, CountsHandPlacedPoints) {
  // three points straight ahead at 1 m: bin 54, index 51 (tests above)
  std::vector<Eigen::Vector3f> points = Copies({0, 0, -1}, 3);
  // two at +x, 2 m: bin 0, index 25
  Append(points, Copies({2, 0.5f, 0}, 2));
  const PolarHistogram h = ComputePolarHistogram(points, kThesis);
  ASSERT_EQ(h.counts.size(), 72u * 256u);  // 72 x 256 (§3.3.1)
  EXPECT_EQ(h.Count(54, 51), 3u);
  EXPECT_EQ(h.Count(0, 25), 2u);
  EXPECT_EQ(Total(h.counts), 5u);  // nothing else
}

TEST(PolarHistogram, ClearsCellsBelowTheThreshold) {
  // bin 54: two points at 1 m, under min_count = 3; bin 0: three points at 1 m, kept
  std::vector<Eigen::Vector3f> points = Copies({0, 0, -1}, 2);
  Append(points, Copies({1, 0, 0}, 3));
  const PolarHistogram h = ComputePolarHistogram(points, kThesis);
  EXPECT_EQ(h.Count(54, 51), 2u);               // counted,
  EXPECT_EQ(h.thresholded[54 * 256 + 51], 0u);  // then cleared (outlier filter, §3.3.1)
  EXPECT_EQ(h.nearest_index[54], -1);           // so no obstacle there
  EXPECT_EQ(h.thresholded[0 * 256 + 51], 3u);   // 3 >= min_count stays
  EXPECT_EQ(h.nearest_index[0], 51);
  ASSERT_EQ(h.centroids.size(), 1u);
  EXPECT_EQ(h.centroids[0].w(), 0.0f);  // the fourth component is the bin

  // with min_count = 1 every counted cell is an obstacle
  PolarHistogramParams params;
  params.min_count = 1;
  EXPECT_EQ(ComputePolarHistogram(points, params).nearest_index[54], 51);
}

TEST(PolarHistogram, NearestObstacleIsTheLargestRemainingIndex) {
  // bin 54: five points at 2 m (i = 25), three at 1 m (i = 51), two at 0.5 m (i = 102, outliers)
  std::vector<Eigen::Vector3f> points = Copies({0, 0, -2}, 5);
  Append(points, Copies({0, 0, -1}, 3));
  Append(points, Copies({0, 0, -0.5f}, 2));
  const PolarHistogram h = ComputePolarHistogram(points, kThesis);
  // the largest disparity above the threshold is the nearest obstacle (§3.3.1)
  EXPECT_EQ(h.nearest_index[54], 51);
  // Eq. 3.5: 0.2 / (51 / 255) = 1 m
  EXPECT_NEAR(h.NearestDistanceM(54, kThesis), 1.0, 1e-12);
  EXPECT_EQ(h.NearestDistanceM(0, kThesis), std::numeric_limits<double>::infinity());
}

TEST(PolarHistogram, CentroidFollowsEq34To36) {
  const Eigen::Vector4f c = CentroidOf(54, 51, kThesis);
  // Eq. 3.4: theta = 54 * 5 + 2.5 = 272.5 deg; Eq. 3.5: r = 0.2 / (51 / 255) = 1 m; Eq. 3.6
  EXPECT_NEAR(c.x(), std::cos(272.5 * kDegToRad), 1e-6);  // 0.0436
  EXPECT_NEAR(c.z(), std::sin(272.5 * kDegToRad), 1e-6);  // -0.9990
  EXPECT_EQ(c.y(), 1.0f);                                 // Y = 1 (Eq. 3.6)
  EXPECT_EQ(c.w(), 54.0f);                                // the bin (§3.4.3)

  // the histogram of three points straight ahead at 1 m reports exactly that centroid
  const PolarHistogram h = ComputePolarHistogram(Copies({0, 0, -1}, 3), kThesis);
  ASSERT_EQ(h.centroids.size(), 1u);
  EXPECT_EQ(h.centroids[0], c);
}

TEST(PolarHistogram, CentroidRangeIsWithinOneBinOfThePointRange) {
  for (double r_m : {0.35, 0.9, 1.3, 2.7, 4.2, 7.5, 20.0}) {
    const PolarHistogram h = ComputePolarHistogram(Copies(PointAt(52.5, r_m), 3), kThesis);
    ASSERT_EQ(h.centroids.size(), 1u) << r_m;
    const Eigen::Vector4f c = h.centroids[0];
    EXPECT_EQ(c.w(), 10.0f) << r_m;  // 52.5 deg is the middle of bin 10
    const double centroid_r_m = std::hypot(c.x(), c.z());
    const int i = DisparityIndexOfRange(r_m, kThesis);
    // Eq. 3.5 on the point's own index
    EXPECT_NEAR(centroid_r_m, 0.2 / (i / 255.0), 1e-5) << r_m;
    // the floor of Eq. 3.3 rounds the disparity down, so the range up, by less than one bin
    EXPECT_GE(centroid_r_m, r_m - 1e-5) << r_m;
    EXPECT_LT(centroid_r_m - r_m, 0.2 / (i / 255.0) - 0.2 / ((i + 1) / 255.0)) << r_m;
  }
}

TEST(PolarHistogram, CentroidsComeInIncreasingBinOrder) {
  // obstacles in bins 60, 5 and 30, given in that order
  std::vector<Eigen::Vector3f> points = Copies(PointAt(60 * 5 + 1, 1.5), 3);
  Append(points, Copies(PointAt(5 * 5 + 1, 1.5), 3));
  Append(points, Copies(PointAt(30 * 5 + 1, 1.5), 3));
  const PolarHistogram h = ComputePolarHistogram(points, kThesis);
  ASSERT_EQ(h.centroids.size(), 3u);
  EXPECT_EQ(h.centroids[0].w(), 5.0f);
  EXPECT_EQ(h.centroids[1].w(), 30.0f);
  EXPECT_EQ(h.centroids[2].w(), 60.0f);
}

TEST(PolarHistogram, FarPointsCountButAreNoObstacle) {
  // 60 m: 51 / 60 = 0.85, index 0, where Eq. 3.5 would give an infinite range
  const PolarHistogram h = ComputePolarHistogram(Copies({0, 0, -60}, 5), kThesis);
  EXPECT_EQ(h.Count(54, 0), 5u);
  EXPECT_EQ(h.nearest_index[54], -1);
  EXPECT_TRUE(h.centroids.empty());
}

TEST(PolarHistogram, SkipsNaNAndInfinitePoints) {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  constexpr float kInf = std::numeric_limits<float>::infinity();
  std::vector<Eigen::Vector3f> points = Copies({0, 0, -1}, 3);
  points.push_back({kNaN, 0, -1});
  points.push_back({0, kNaN, -1});
  points.push_back({0, 0, kNaN});
  points.push_back({kInf, 0, -1});
  points.push_back({0, 0, -kInf});
  const PolarHistogram h = ComputePolarHistogram(points, kThesis);
  EXPECT_EQ(Total(h.counts), 3u);  // only the three finite points
  EXPECT_EQ(h.Count(54, 51), 3u);
}

TEST(PolarHistogram, EmptyInputHasNoCentroids) {
  const PolarHistogram h = ComputePolarHistogram({}, kThesis);
  EXPECT_EQ(h.counts.size(), 72u * 256u);
  EXPECT_EQ(Total(h.counts), 0u);
  EXPECT_EQ(h.nearest_index, std::vector<int>(72, -1));
  EXPECT_TRUE(h.centroids.empty());
}

TEST(PolarHistogram, PointsAtTheOriginAreNearestInBin0) {
  // r = 0: 0.2 / 0 = inf, clamped to 1 (Listing 4.4): index 255 of bin 0 (atan2(0, 0) = 0)
  const PolarHistogram h = ComputePolarHistogram(Copies({0, -1, 0}, 3), kThesis);
  EXPECT_EQ(h.Count(0, 255), 3u);
  EXPECT_EQ(h.nearest_index[0], 255);
}

TEST(PolarHistogram, RejectsImpossibleParameters) {
  PolarHistogramParams params;
  params.angle_bins = 70;  // not a multiple of 4
  EXPECT_THROW(ComputePolarHistogram({}, params), std::invalid_argument);
  params = {};
  params.disparity_bins = 1;
  EXPECT_THROW(ComputePolarHistogram({}, params), std::invalid_argument);
  params = {};
  params.focal_baseline_m = 0;
  EXPECT_THROW(ComputePolarHistogram({}, params), std::invalid_argument);
}

TEST(PolarHistogram, OtherBinCountsFollowTheSameFormulas) {
  // 8 sectors of 45 deg and 64 disparity bins: straight ahead at 2 m is k = 270 / 45 = 6,
  // i = floor(0.2 / 2 * 63) = 6, back at (6 * 45 + 22.5) deg, 0.2 / (6 / 63) = 2.1 m
  PolarHistogramParams params;
  params.angle_bins = 8;
  params.disparity_bins = 64;
  const PolarHistogram h = ComputePolarHistogram(Copies({0, 0, -2}, 3), params);
  EXPECT_EQ(h.nearest_index[6], 6);
  ASSERT_EQ(h.centroids.size(), 1u);
  EXPECT_NEAR(std::hypot(h.centroids[0].x(), h.centroids[0].z()), 2.1, 1e-5);
  EXPECT_NEAR(std::atan2(h.centroids[0].z(), h.centroids[0].x()) / kDegToRad + 360.0, 292.5, 1e-4);
}

}  // namespace
}  // namespace vwc::core
