#pragma once
// The soft path-following constraint (paper IV.B): a "carrot" runs along the guiding polyline
// `lookahead` ahead of the robot's projection onto it, and every node gets the acceleration
//   a = kp * clamp(carrot - c, lookahead) - kd * v_c
// (c, v_c: centroid position and velocity). A uniform acceleration moves the robot without
// deforming it; the deformation comes from the obstacles resisting the motion.
#include <Eigen/Core>
#include <vector>

namespace softpath::planning {

class PathFollower {
 public:
  PathFollower() = default;
  // `points`: the polyline to follow (at least one point); reach: distance at which a vertex
  // counts as reached.
  PathFollower(std::vector<Eigen::Vector3d> points, double lookahead, double reach);

  // Updates the current segment from the centroid c; returns the carrot.
  Eigen::Vector3d update(const Eigen::Vector3d& c);
  // Acceleration for every node.
  Eigen::Vector3d acceleration(const Eigen::Vector3d& c, const Eigen::Vector3d& v_c, double kp,
                               double kd) const;

  // Index of the last polyline vertex reached (0 at the start) and of the one being approached.
  int lastReached() const { return segment_; }
  int target() const { return std::min(segment_ + 1, static_cast<int>(points_.size()) - 1); }
  // Progress along the polyline: arc length of the projection minus the distance off the path.
  double progress() const { return progress_; }
  const std::vector<Eigen::Vector3d>& points() const { return points_; }

 private:
  std::vector<Eigen::Vector3d> points_;
  std::vector<double> arc_;  // arc length at each vertex
  double lookahead_ = 1, reach_ = 0.5;
  int segment_ = 0;
  double progress_ = 0;
  Eigen::Vector3d carrot_ = Eigen::Vector3d::Zero();
};

}  // namespace softpath::planning
