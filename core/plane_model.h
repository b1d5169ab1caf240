// PCL's RANSAC plane model (§4.3.3) with a faster inlier count. RANSAC spends most of its time
// counting the points within the threshold of each hypothesis; Debian's PCL is built for plain
// x86-64 (no SSE4.1), so its own count takes one point at a time.
#pragma once

#include <pcl/point_types.h>
#include <pcl/sample_consensus/sac_model_plane.h>

namespace vwc::core {

// pcl::SampleConsensusModelPlane over every point of a cloud, whose countWithinDistance and
// selectWithinDistance give PCL's results exactly, in loops the compiler vectorises. Built on a
// whole cloud: with as many indices as points it takes them to be 0..N-1 (not for setIndices).
class PlaneModel : public pcl::SampleConsensusModelPlane<pcl::PointXYZ> {
 public:
  using SampleConsensusModelPlane::SampleConsensusModelPlane;

  // The points with |a x + b y + c z + d| < threshold, summed in the order of PCL's Eigen dot
  // product, ((a x + c z) + (b y + d)), and compared in float against the largest float below
  // the threshold (PCL compares in double). Falls back to PCL's count for a subset of indices.
  std::size_t countWithinDistance(const Eigen::VectorXf& coefficients,
                                  double threshold) const override;
  // The same points as indices, and their distances as PCL keeps them (error_sqr_dists_).
  void selectWithinDistance(const Eigen::VectorXf& coefficients, double threshold,
                            pcl::Indices& inliers) override;
};

}  // namespace vwc::core
