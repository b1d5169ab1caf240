// core's RANSAC plane fit takes the steps of pcl::SACSegmentation itself so that the binaries
// need libpcl_sample_consensus only; this checks it against SACSegmentation, bit for bit.
#include <gtest/gtest.h>
#include <pcl/ModelCoefficients.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <random>

#include "core/ground_detection.h"

namespace vwc::core {
namespace {

// What the device pipeline asked of PCL before (SACSegmentation, plane, RANSAC, defaults).
PclPlane SacSegmentation(const std::vector<Eigen::Vector3f>& points, double threshold_m,
                         int max_iterations) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const Eigen::Vector3f& p : points) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(threshold_m);
  seg.setMaxIterations(max_iterations);
  seg.setInputCloud(cloud);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  seg.segment(inliers, coefficients);
  return {coefficients.values, static_cast<int>(inliers.indices.size())};
}

// A floor 1.1 m below with 1 cm of noise, and a box of clutter above it.
std::vector<Eigen::Vector3f> FloorAndClutter(unsigned seed, int floor_points, int clutter_points) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> x(-2.0f, 2.0f), z(-4.0f, -0.5f), y(-1.0f, 0.5f);
  std::normal_distribution<float> noise(0.0f, 0.01f);
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < floor_points; ++i) points.emplace_back(x(rng), -1.1f + noise(rng), z(rng));
  for (int i = 0; i < clutter_points; ++i) points.emplace_back(x(rng), y(rng), z(rng));
  return points;
}

TEST(SegmentPlanePcl, MatchesPclSacSegmentationBitForBit) {
  // the thesis's RANSAC settings (core/ground_detection.h: 3 cm, and a smaller and a larger
  // iteration budget); mostly floor, half floor, and too few points for a plane
  for (const auto& [floor, clutter] : {std::pair{3000, 500}, {800, 800}, {2, 0}}) {
    for (const int iterations : {50, 200}) {
      const std::vector<Eigen::Vector3f> points = FloorAndClutter(7, floor, clutter);
      const PclPlane ours = SegmentPlanePcl(points, 0.03, iterations);
      const PclPlane pcl = SacSegmentation(points, 0.03, iterations);
      EXPECT_EQ(ours.coefficients, pcl.coefficients) << floor << " floor points, " << iterations;
      EXPECT_EQ(ours.inliers, pcl.inliers) << floor << " floor points, " << iterations;
    }
  }
}

TEST(SegmentPlanePcl, FindsTheFloorOfAFloorAndClutterCloud) {
  const PclPlane plane = SegmentPlanePcl(FloorAndClutter(11, 3000, 500), 0.03, 200);
  ASSERT_EQ(plane.coefficients.size(), 4u);  // a, b, c, d
  // the floor y = -1.1: normal along y, |d / b| = 1.1 m (the cloud above), within the noise
  EXPECT_NEAR(std::abs(plane.coefficients[1]), 1.0, 1e-3);
  EXPECT_NEAR(plane.coefficients[3] / plane.coefficients[1], 1.1, 0.005);
  // nearly every floor point is within 3 cm (3 sigma of 1 cm noise), plus clutter that falls
  // into the band (500 points over 1.5 m of height: about 20)
  EXPECT_GT(plane.inliers, 2950);
  EXPECT_LT(plane.inliers, 3100);
}

}  // namespace
}  // namespace vwc::core
