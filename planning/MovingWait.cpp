#include "planning/MovingWait.h"

#include <algorithm>
#include <cmath>

namespace softpath::planning {

bool MovingWait::blockedAhead(const PathFollower& follower, const Eigen::Vector3d& c, double speed,
                              double t) const {
  const std::vector<Eigen::Vector3d>& pts = follower.points();
  // From the robot's projection on its segment along the polyline, a point every `spacing`.
  int k = follower.lastReached();
  const int last = static_cast<int>(pts.size()) - 1;
  Eigen::Vector3d at = c;
  if (k < last) {
    const Eigen::Vector3d ab = pts[k + 1] - pts[k];
    const double len2 = ab.squaredNorm();
    const double u = len2 > 0 ? std::clamp((c - pts[k]).dot(ab) / len2, 0.0, 1.0) : 0.0;
    at = pts[k] + u * ab;
  }
  // The robot reaches its projection first; time runs from there on at `speed`.
  double s = 0;
  const double travel = std::max(speed, 1e-9);
  while (s <= p_.horizon) {
    if (p_.distance(at, t + s / travel) < p_.clearance) return true;
    if (k >= last) break;
    double step = p_.spacing;
    while (k < last && step > 0) {  // walk `spacing` along the polyline
      const double left = (pts[k + 1] - at).norm();
      if (left > step) {
        at += step * (pts[k + 1] - at) / left;
        step = 0;
      } else {
        at = pts[k + 1];
        step -= left;
        ++k;
      }
    }
    s += p_.spacing;
  }
  return false;
}

bool MovingWait::update(const PathFollower& follower, const Eigen::Vector3d& c, double speed,
                        double t) {
  const bool blocked = blockedAhead(follower, c, speed, t);
  if (blocked && !waiting_) {
    waiting_ = true;
    hold_ = c;
    since_ = t;
    ++waits_;
  } else if (!blocked) {
    waiting_ = false;
  }
  if (waiting_) waited_ += std::max(0.0, t - last_);
  last_ = t;
  return waiting_;
}

}  // namespace softpath::planning
