#pragma once
// Scripted rigid motion of an obstacle (obstacles[].motion; docs/moving-obstacles.md). The
// obstacle's mesh as configured is its rest placement; at time t it is at x = R(t) p + T(t).
// Queries at time t take the query point into the rest frame (p = R^T (x - T)), so that a moving
// obstacle keeps the acceleration structures it was built with.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "core/Config.h"
#include "geometry/ObstacleSet.h"

namespace softpath::geometry {

struct RigidPose {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return rotation * p + translation; }
  Eigen::Vector3d applyInverse(const Eigen::Vector3d& x) const {
    return rotation.conjugate() * (x - translation);
  }
};

struct PoseKeyframe {
  double t = 0;
  RigidPose pose;
};

class ObstacleMotion {
 public:
  ObstacleMotion() = default;  // at rest
  // Constant velocity `v` and angular velocity `omega` [rad/s] about the point that is at
  // `pivot` at t = 0.
  static ObstacleMotion constantVelocity(const Eigen::Vector3d& v, const Eigen::Vector3d& omega,
                                         const Eigen::Vector3d& pivot);
  // Keyframes with increasing t (at least one): translation linear and rotation slerped between
  // neighbours, held before the first and after the last; with period > 0 the pose at t is the
  // pose at t mod period. Throws std::invalid_argument on unsorted or non-finite input.
  static ObstacleMotion keyframed(std::vector<PoseKeyframe> keys, double period);
  // From the config section (degrees turned into radians and quaternions).
  static ObstacleMotion fromConfig(const core::MotionConfig& c);

  RigidPose pose(double t) const;
  // Velocity at time t of the obstacle's material point that is at world position x then.
  Eigen::Vector3d pointVelocity(const Eigen::Vector3d& x, double t) const;

 private:
  // Translation rate and world angular velocity at time t.
  void rates(double t, Eigen::Vector3d& translation_rate, Eigen::Vector3d& omega) const;
  double wrap(double t) const;

  bool keyed_ = false;
  Eigen::Vector3d v_ = Eigen::Vector3d::Zero(), omega_ = Eigen::Vector3d::Zero(),
                  pivot_ = Eigen::Vector3d::Zero();
  std::vector<PoseKeyframe> keys_;
  double period_ = 0;
};

// One moving obstacle: its surface in the rest frame and its motion.
struct MovingObstacle {
  ObstacleSet rest;
  ObstacleMotion motion;
  int index = -1;  // obstacles[index] of the config
  // Inside test of a world point at time t.
  bool isInside(const Eigen::Vector3d& x, double t) const {
    return rest.isInside(motion.pose(t).applyInverse(x));
  }
};

}  // namespace softpath::geometry
