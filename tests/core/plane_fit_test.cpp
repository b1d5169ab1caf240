// core's RANSAC plane fit takes the steps of pcl::SACSegmentation itself so that the binaries
// need libpcl_sample_consensus only; this checks it against SACSegmentation, bit for bit.
#include <gtest/gtest.h>
#include <pcl/ModelCoefficients.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <random>

#include "core/ground_detection.h"
#include "core/plane_model.h"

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

TEST(PlaneModel, CountsAndSelectsTheInliersExactlyAsPcl) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (int i = 0; i < 5000; ++i) cloud->push_back(pcl::PointXYZ(u(rng), u(rng), u(rng)));
  PlaneModel ours(cloud, false);
  pcl::SampleConsensusModelPlane<pcl::PointXYZ> pcl(cloud, false);
  int differing_from_naive = 0;
  for (int trial = 0; trial < 500; ++trial) {
    // a random plane, and 50 points put right at its 3 cm threshold (the thesis's RANSAC
    // distance), where the order of the float sums decides
    Eigen::Vector3f n(u(rng), u(rng), u(rng));
    n.normalize();
    Eigen::VectorXf c(4);
    c << n.x(), n.y(), n.z(), 0.3f * u(rng);
    for (int k = 0; k < 50; ++k) {
      const Eigen::Vector3f p(u(rng), u(rng), u(rng));
      const Eigen::Vector3f q = p - (n.dot(p) + c[3] - (k % 2 ? 0.03f : -0.03f)) * n;
      (*cloud)[k] = pcl::PointXYZ(q.x(), q.y(), q.z());
    }
    ASSERT_EQ(ours.countWithinDistance(c, 0.03), pcl.countWithinDistance(c, 0.03)) << trial;
    pcl::Indices ours_inliers, pcl_inliers;
    ours.selectWithinDistance(c, 0.03, ours_inliers);
    pcl.selectWithinDistance(c, 0.03, pcl_inliers);
    ASSERT_EQ(ours_inliers, pcl_inliers) << trial;
    // the same count summed left to right differs: the test can tell the orders apart
    std::size_t naive = 0;
    for (const pcl::PointXYZ& p : *cloud)
      naive += std::abs(c[0] * p.x + c[1] * p.y + c[2] * p.z + c[3]) < 0.03;
    differing_from_naive += naive != pcl.countWithinDistance(c, 0.03);
  }
  EXPECT_GT(differing_from_naive, 0);
  // a model of the wrong size counts nothing, as in PCL
  EXPECT_EQ(ours.countWithinDistance(Eigen::VectorXf::Zero(3), 0.03), 0u);
}

}  // namespace
}  // namespace vwc::core
