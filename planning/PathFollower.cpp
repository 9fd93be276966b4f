#include "planning/PathFollower.h"

#include <algorithm>
#include <stdexcept>

namespace softpath::planning {

PathFollower::PathFollower(std::vector<Eigen::Vector3d> points, double lookahead, double reach)
    : points_(std::move(points)), lookahead_(lookahead), reach_(reach) {
  if (points_.empty()) throw std::invalid_argument("PathFollower: empty path");
  arc_.assign(points_.size(), 0.0);
  for (std::size_t k = 1; k < points_.size(); ++k)
    arc_[k] = arc_[k - 1] + (points_[k] - points_[k - 1]).norm();
  carrot_ = points_.front();
}

Eigen::Vector3d PathFollower::update(const Eigen::Vector3d& c) {
  const int last = static_cast<int>(points_.size()) - 1;
  // Advance past every vertex that is reached, or whose segment the robot has gone beyond.
  while (segment_ < last) {
    const Eigen::Vector3d& a = points_[segment_];
    const Eigen::Vector3d& b = points_[segment_ + 1];
    const Eigen::Vector3d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? (c - a).dot(ab) / len2 : 1.0;
    if ((c - b).norm() <= reach_ || (t >= 1.0 && segment_ + 1 < last))
      ++segment_;
    else
      break;
  }
  // Projection onto the current segment, then the carrot lookahead further along the polyline.
  double s = arc_[segment_];
  Eigen::Vector3d projection = points_[segment_];
  if (segment_ < last) {
    const Eigen::Vector3d& a = points_[segment_];
    const Eigen::Vector3d ab = points_[segment_ + 1] - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? std::clamp((c - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    projection = a + t * ab;
    s += t * std::sqrt(len2);
  }
  progress_ = s - (c - projection).norm();
  const double goal_s = std::min(s + lookahead_, arc_.back());
  int k = segment_;
  while (k < last && arc_[k + 1] < goal_s) ++k;
  if (k >= last) {
    carrot_ = points_.back();
  } else {
    const double seg = arc_[k + 1] - arc_[k];
    const double u = seg > 0 ? (goal_s - arc_[k]) / seg : 0.0;
    carrot_ = points_[k] + u * (points_[k + 1] - points_[k]);
  }
  return carrot_;
}

Eigen::Vector3d PathFollower::acceleration(const Eigen::Vector3d& c, const Eigen::Vector3d& v_c,
                                           double kp, double kd) const {
  Eigen::Vector3d e = carrot_ - c;
  const double n = e.norm();
  if (n > lookahead_) e *= lookahead_ / n;
  return kp * e - kd * v_c;
}

}  // namespace softpath::planning
