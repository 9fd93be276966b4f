// Scripted rigid motion of obstacles: poses between keyframes, the period, the velocity of a
// material point against finite differences of the pose, and bad keyframes refused.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "geometry/ObstacleMotion.h"
#include "geometry/Primitives.h"

using namespace softpath;
using geometry::ObstacleMotion;
using geometry::PoseKeyframe;
using geometry::RigidPose;

namespace {

RigidPose pose(const Eigen::Vector3d& axis_angle_rad, const Eigen::Vector3d& t) {
  RigidPose p;
  const double a = axis_angle_rad.norm();
  if (a > 0) p.rotation = Eigen::AngleAxisd(a, axis_angle_rad / a);
  p.translation = t;
  return p;
}

// The velocity of the material point at x at time t, by central differences of the pose.
Eigen::Vector3d differenced(const ObstacleMotion& m, const Eigen::Vector3d& x, double t) {
  const double h = 1e-6;
  const Eigen::Vector3d p = m.pose(t).applyInverse(x);
  return (m.pose(t + h).apply(p) - m.pose(t - h).apply(p)) / (2 * h);
}

}  // namespace

TEST(ObstacleMotion, ConstantVelocityTurnsAboutItsPivot) {
  const Eigen::Vector3d pivot(1, 2, 0), v(0.5, 0, 0), omega(0, 0, std::numbers::pi / 2);
  const ObstacleMotion m = ObstacleMotion::constantVelocity(v, omega, pivot);
  // After 1 s: a quarter turn about z through the pivot (which itself moved by v).
  const RigidPose p = m.pose(1.0);
  EXPECT_TRUE(p.apply(pivot).isApprox(pivot + v, 1e-12));
  EXPECT_TRUE(p.apply(pivot + Eigen::Vector3d(1, 0, 0))
                  .isApprox(pivot + v + Eigen::Vector3d(0, 1, 0), 1e-12));
  for (double t : {0.0, 0.3, 2.7})
    for (const Eigen::Vector3d& x : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(3, -1, 2)})
      EXPECT_LT((m.pointVelocity(x, t) - differenced(m, x, t)).norm(), 1e-6) << "t " << t;
}

TEST(ObstacleMotion, KeyframesInterpolateHoldAndRepeat) {
  std::vector<PoseKeyframe> keys = {
      {0.0, pose({0, 0, 0}, {0, 0, 0})},
      {1.0, pose({0, 0, std::numbers::pi / 2}, {2, 0, 0})},
      {3.0, pose({0, 0, 0}, {0, 0, 0})},
  };
  const ObstacleMotion once = ObstacleMotion::keyframed(keys, 0.0);
  EXPECT_TRUE(once.pose(0.5).translation.isApprox(Eigen::Vector3d(1, 0, 0), 1e-12));
  EXPECT_NEAR(Eigen::AngleAxisd(once.pose(0.5).rotation).angle(), std::numbers::pi / 4, 1e-12);
  EXPECT_TRUE(once.pose(2.0).translation.isApprox(Eigen::Vector3d(1, 0, 0), 1e-12));
  EXPECT_TRUE(once.pose(-1.0).translation.isZero());  // held before the first
  EXPECT_TRUE(once.pose(7.0).translation.isZero());   // and after the last
  EXPECT_TRUE(once.pointVelocity({4, 4, 4}, 7.0).isZero());
  const ObstacleMotion looped = ObstacleMotion::keyframed(keys, 3.0);
  EXPECT_TRUE(looped.pose(6.5).translation.isApprox(once.pose(0.5).translation, 1e-12));
  EXPECT_TRUE(looped.pose(6.5).rotation.isApprox(once.pose(0.5).rotation, 1e-12));
  for (double t : {0.25, 0.75, 1.5, 2.9, 3.4})
    for (const Eigen::Vector3d& x : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, -2, 0.5)})
      EXPECT_LT((looped.pointVelocity(x, t) - differenced(looped, x, t)).norm(), 1e-6) << "t " << t;
}

TEST(ObstacleMotion, BadKeyframesAreRefused) {
  const RigidPose id;
  EXPECT_THROW(ObstacleMotion::keyframed({}, 0), std::invalid_argument);
  EXPECT_THROW(ObstacleMotion::keyframed({{1.0, id}, {1.0, id}}, 0), std::invalid_argument);
  EXPECT_THROW(ObstacleMotion::keyframed({{1.0, id}, {0.5, id}}, 0), std::invalid_argument);
  EXPECT_THROW(ObstacleMotion::keyframed({{std::nan(""), id}}, 0), std::invalid_argument);
  EXPECT_THROW(ObstacleMotion::keyframed({{0.0, id}, {2.0, id}}, 1.0), std::invalid_argument);
  EXPECT_NO_THROW(ObstacleMotion::keyframed({{0.0, id}, {2.0, id}}, 2.0));
}

TEST(ObstacleMotion, InsideTestFollowsThePose) {
  geometry::MovingObstacle door;
  door.rest.add(geometry::box({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}));
  door.rest.finalize(0.5, 1.0);
  door.motion =
      ObstacleMotion::constantVelocity({1, 0, 0}, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_TRUE(door.isInside({0, 0, 0}, 0.0));
  EXPECT_FALSE(door.isInside({0, 0, 0}, 2.0));
  EXPECT_TRUE(door.isInside({2, 0, 0}, 2.0));
}
