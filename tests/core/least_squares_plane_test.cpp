#include "core/least_squares_plane.h"

#include <gtest/gtest.h>

#include <cmath>

namespace vwc::core {
namespace {

// Points of the plane z = 0.1 x - 0.2 y + 2 on a 5 x 5 grid, lifted alternately by +-h along z.
std::vector<Eigen::Vector3d> TiltedGrid(double h_m, const Eigen::Vector3d& shift) {
  std::vector<Eigen::Vector3d> points;
  for (int i = -2; i <= 2; ++i)
    for (int j = -2; j <= 2; ++j) {
      const double x = 0.5 * i, y = 0.5 * j, lift = ((i + j) % 2 == 0 ? h_m : -h_m);
      points.push_back(shift + Eigen::Vector3d(x, y, 0.1 * x - 0.2 * y + 2 + lift));
    }
  return points;
}

TEST(LeastSquaresPlane, FindsThePlaneOfPointsOnIt) {
  const PlaneFit fit = FitPlane(TiltedGrid(0, Eigen::Vector3d::Zero()));
  // the normal of z = 0.1 x - 0.2 y + 2 is (0.1, -0.2, -1), normalised; its sign is free
  const Eigen::Vector3d expected = Eigen::Vector3d(0.1, -0.2, -1).normalized();
  EXPECT_NEAR(std::abs(fit.normal.dot(expected)), 1.0, 1e-12);
  // the grid is symmetric about x = y = 0, where the plane is at z = 2
  EXPECT_NEAR((fit.centroid - Eigen::Vector3d(0, 0, 2)).norm(), 0, 1e-12);
}

TEST(LeastSquaresPlane, MomentsFarFromTheOriginLoseNoPrecision) {
  // millimetre noise 1000 km from the origin (the sums are about the first point): the same
  // plane as at the origin, shifted
  const Eigen::Vector3d far(1e6, -2e6, 5e5);
  const PlaneFit near_fit = FitPlane(TiltedGrid(0.001, Eigen::Vector3d::Zero()));
  PlaneMoments moments;
  for (const Eigen::Vector3d& p : TiltedGrid(0.001, far)) moments.Add(p);
  ASSERT_EQ(moments.Count(), 25u);  // the 5 x 5 grid
  const PlaneFit far_fit = moments.Fit();
  EXPECT_NEAR(std::abs(far_fit.normal.dot(near_fit.normal)), 1.0, 1e-9);
  EXPECT_NEAR((far_fit.centroid - far - near_fit.centroid).norm(), 0, 1e-6);
}

TEST(LeastSquaresPlane, MomentsFromSumsFitAsThePointsDo) {
  // the sums of the lifted grid about a point of its own, taken by hand, give the plane that
  // adding the points one by one gives
  const std::vector<Eigen::Vector3d> points = TiltedGrid(0.01, Eigen::Vector3d(3, -1, 0.5));
  const Eigen::Vector3d origin = points[7];
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points)
    sum += p - origin, outer += (p - origin) * (p - origin).transpose();
  const PlaneMoments from_sums = PlaneMoments::FromSums(origin, points.size(), sum, outer);
  ASSERT_EQ(from_sums.Count(), 25u);  // the 5 x 5 grid
  const PlaneFit expected = FitPlane(points), fit = from_sums.Fit();
  EXPECT_NEAR(std::abs(fit.normal.dot(expected.normal)), 1.0, 1e-12);
  EXPECT_NEAR((fit.centroid - expected.centroid).norm(), 0, 1e-12);
}

}  // namespace
}  // namespace vwc::core
