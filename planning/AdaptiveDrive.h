#pragma once
// The path drive's strength, adapted to how close the robot is to its hard limits. A fixed gain
// suits one scene: strong enough to push a ball through a cup's rim, it bends a capsule round a
// tunnel's corner beyond the strain limit. The drive scales the configured gain kp by
//   ease(u) * boost(stall) * cap,
// where u = max(strain / max_strain, pressure change / max_pressure_change, penetration /
// contact tolerance) is the robot's use of its limits after the last step. ease is 1 below
// ease_start, falls linearly to floor at ease_end, and recovers at most at `recovery` per simulated
// second, so that a squeeze is pushed through slowly and quasi-statically, with less dynamic
// overshoot. boost grows while the robot makes no progress (from a quarter of stall_time on, to
// max_boost at three quarters), so that a gentle drive does not stall where a stronger one would
// pass; it fades out as ease falls to its floor, since a robot stalled at its limits cannot be
// pushed through. cap halves at each gentle retry of a link that broke a limit. The damping follows
// the square root of boost and cap, keeping the centroid critically damped; easing keeps the full
// damping, so that the robot slows down.
#include "core/Config.h"
#include "core/Limits.h"

namespace softpath::planning {

struct AdaptiveDriveParams {
  bool enabled = true;
  double ease_start = 0.6, ease_end = 0.95;  // limit use at which easing starts and bottoms out
  double floor = 0.1;                        // smallest ease factor
  double recovery = 2.0;                     // ease factor regained per simulated second, at most
  double max_boost = 4.0;                    // largest stall boost
  // Obstacle features pressed into the skin count as limit use too, relative to this depth (the
  // contact tolerance; 0: not counted).
  double penetration_scale = 0;
};

class AdaptiveDrive {
 public:
  AdaptiveDrive(double gain, double damping, double stall_time, AdaptiveDriveParams params);

  double gain() const { return gain_ * scale(); }
  double damping() const;
  double scale() const;

  // After a step: the robot's limit use, and the simulated time since it last made progress.
  void observe(const core::LimitCheck& check, const core::LimitsConfig& limits, double penetration,
               double stalled_for, double dt);
  // A gentle retry: the cap halves, the boost and easing start over.
  void soften();
  // A new milestone reached or a new path: full strength again.
  void restore();
  double cap() const { return cap_; }

 private:
  double effectiveBoost() const;

  double gain_, damping_, stall_time_;
  AdaptiveDriveParams params_;
  double ease_ = 1, boost_ = 1, cap_ = 1;
};

// ease(u): 1 up to start, linear to floor at end, floor beyond.
double easeFactor(double use, const AdaptiveDriveParams& params);

}  // namespace softpath::planning
