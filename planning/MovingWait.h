#pragma once
// Waiting for moving obstacles (docs/moving-obstacles.md). The roadmap is built against the
// static obstacles alone; while the robot follows its path, the path ahead of it (up to
// `horizon` along the polyline) is checked against the moving obstacles at the times the robot
// will get to each point, estimated from its speed. While some point would then be nearer than
// `clearance` to a moving obstacle, the robot holds where it was when the block was seen; a
// block that lasts longer than `max_wait` is a failed link (pruned and replanned as a stall).
#include <Eigen/Core>
#include <functional>
#include <vector>

#include "planning/PathFollower.h"

namespace softpath::planning {

struct MovingWaitParams {
  // Distance from a point to the nearest moving obstacle at time t (0 inside one).
  std::function<double(const Eigen::Vector3d&, double)> distance;
  double clearance = 1;  // the robot's radius: a point nearer than this is blocked
  double horizon = 3;    // path length ahead that is checked
  double spacing = 0.25;
  double max_wait = 10;  // simulation.max_wait
};

class MovingWait {
 public:
  explicit MovingWait(MovingWaitParams params) : p_(std::move(params)) {}

  // Before each step, at time t with the robot's centroid c moving at `speed` along the path of
  // `follower`: true while the robot should hold (holdPoint()).
  bool update(const PathFollower& follower, const Eigen::Vector3d& c, double speed, double t);
  const Eigen::Vector3d& holdPoint() const { return hold_; }
  bool timedOut(double t) const { return waiting_ && t - since_ > p_.max_wait; }
  void reset() { waiting_ = false; }  // after a restore: the next block is a new wait
  int waits() const { return waits_; }
  double waitedSeconds() const { return waited_; }

 private:
  bool blockedAhead(const PathFollower& follower, const Eigen::Vector3d& c, double speed,
                    double t) const;
  MovingWaitParams p_;
  bool waiting_ = false;
  Eigen::Vector3d hold_ = Eigen::Vector3d::Zero();
  double since_ = 0, last_ = 0, waited_ = 0;
  int waits_ = 0;
};

}  // namespace softpath::planning
