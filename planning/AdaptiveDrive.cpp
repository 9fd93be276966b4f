#include "planning/AdaptiveDrive.h"

#include <algorithm>
#include <cmath>

namespace softpath::planning {

double easeFactor(double use, const AdaptiveDriveParams& p) {
  if (!(use > p.ease_start)) return 1.0;
  if (use >= p.ease_end) return p.floor;
  const double t = (use - p.ease_start) / (p.ease_end - p.ease_start);
  return 1.0 - t * (1.0 - p.floor);
}

AdaptiveDrive::AdaptiveDrive(double gain, double damping, double stall_time,
                             AdaptiveDriveParams params)
    : gain_(gain), damping_(damping), stall_time_(stall_time), params_(params) {}

// A robot that is stalled while pressed to its limits cannot be pushed through: the boost fades
// out as the ease factor falls to its floor.
double AdaptiveDrive::effectiveBoost() const {
  const double room =
      params_.floor < 1 ? std::clamp((ease_ - params_.floor) / (1 - params_.floor), 0.0, 1.0) : 1.0;
  return 1 + (boost_ - 1) * room;
}

double AdaptiveDrive::scale() const {
  return params_.enabled ? ease_ * effectiveBoost() * cap_ : 1.0;
}

// Easing keeps the full damping: a robot pressed hard against an obstacle should slow down, not
// coast on with less braking. Boost and cap keep the centroid critically damped.
double AdaptiveDrive::damping() const {
  return params_.enabled ? damping_ * std::sqrt(effectiveBoost() * cap_) : damping_;
}

void AdaptiveDrive::observe(const core::LimitCheck& check, const core::LimitsConfig& limits,
                            double penetration, double stalled_for, double dt) {
  if (!params_.enabled) return;
  const double use = std::max(
      {limits.max_strain > 0 ? std::max(check.max_strain, check.max_bend) / limits.max_strain : 0.0,
       limits.max_pressure_change > 0 ? check.pressure_change / limits.max_pressure_change : 0.0,
       params_.penetration_scale > 0 ? penetration / params_.penetration_scale : 0.0});
  const double target = easeFactor(use, params_);
  // Easing acts at once; recovery is rate-limited so that the drive does not snap back the
  // moment a squeeze relaxes.
  ease_ = target < ease_ ? target : std::min(target, ease_ + params_.recovery * dt);
  const double t = std::clamp((stalled_for - 0.25 * stall_time_) / (0.5 * stall_time_), 0.0, 1.0);
  boost_ = 1.0 + t * (params_.max_boost - 1.0);
}

void AdaptiveDrive::soften() {
  cap_ *= 0.5;
  ease_ = 1;
  boost_ = 1;
}

void AdaptiveDrive::restore() {
  cap_ = 1;
  boost_ = 1;
}

}  // namespace softpath::planning
