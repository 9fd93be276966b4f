#include "geometry/ObstacleMotion.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace softpath::geometry {

namespace {
Eigen::Quaterniond rotationVector(const Eigen::Vector3d& r) {
  const double angle = r.norm();
  if (angle == 0) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, r / angle));
}
constexpr double kDegree = std::numbers::pi / 180.0;
}  // namespace

ObstacleMotion ObstacleMotion::constantVelocity(const Eigen::Vector3d& v,
                                                const Eigen::Vector3d& omega,
                                                const Eigen::Vector3d& pivot) {
  if (!v.allFinite() || !omega.allFinite() || !pivot.allFinite())
    throw std::invalid_argument("motion: velocity, angular velocity and pivot must be finite");
  ObstacleMotion m;
  m.v_ = v;
  m.omega_ = omega;
  m.pivot_ = pivot;
  return m;
}

ObstacleMotion ObstacleMotion::keyframed(std::vector<PoseKeyframe> keys, double period) {
  if (keys.empty()) throw std::invalid_argument("motion.keyframes: needs at least one keyframe");
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const PoseKeyframe& f = keys[k];
    const std::string at = "motion.keyframes[" + std::to_string(k) + "]";
    if (!std::isfinite(f.t) || !f.pose.translation.allFinite() ||
        !f.pose.rotation.coeffs().allFinite())
      throw std::invalid_argument(at + ": not finite");
    if (k > 0 && !(f.t > keys[k - 1].t))
      throw std::invalid_argument(at + ".t: must be greater than the previous keyframe's t = " +
                                  std::to_string(keys[k - 1].t) + ", got " + std::to_string(f.t));
    keys[k].pose.rotation.normalize();
  }
  if (!(period >= 0) || !std::isfinite(period))
    throw std::invalid_argument("motion.period: must be >= 0 and finite");
  if (period > 0 && (keys.front().t < 0 || keys.back().t > period))
    throw std::invalid_argument(
        "motion.keyframes: with a period, every t must lie in [0, period = " +
        std::to_string(period) + "]");
  ObstacleMotion m;
  m.keyed_ = true;
  m.keys_ = std::move(keys);
  m.period_ = period;
  return m;
}

ObstacleMotion ObstacleMotion::fromConfig(const core::MotionConfig& c) {
  if (c.keyframes.empty())
    return constantVelocity(c.velocity, kDegree * c.angular_velocity_deg, c.pivot);
  std::vector<PoseKeyframe> keys;
  for (const core::MotionKeyframe& k : c.keyframes)
    keys.push_back({k.t, {rotationVector(kDegree * k.rotation_deg), k.translation}});
  return keyframed(std::move(keys), c.period);
}

double ObstacleMotion::wrap(double t) const {
  if (!(period_ > 0)) return t;
  const double w = std::fmod(t, period_);
  return w < 0 ? w + period_ : w;
}

RigidPose ObstacleMotion::pose(double t) const {
  if (!keyed_) {
    RigidPose p;
    const double angle = omega_.norm() * t;
    if (angle != 0) p.rotation = Eigen::AngleAxisd(angle, omega_.normalized());
    p.translation = pivot_ - p.rotation * pivot_ + v_ * t;
    return p;
  }
  t = wrap(t);
  if (t <= keys_.front().t) return keys_.front().pose;
  if (t >= keys_.back().t) return keys_.back().pose;
  const auto next = std::upper_bound(keys_.begin(), keys_.end(), t,
                                     [](double u, const PoseKeyframe& k) { return u < k.t; });
  const PoseKeyframe &a = *(next - 1), &b = *next;
  const double s = (t - a.t) / (b.t - a.t);
  RigidPose p;
  p.translation = (1 - s) * a.pose.translation + s * b.pose.translation;
  p.rotation = a.pose.rotation.slerp(s, b.pose.rotation);  // the shorter way round
  return p;
}

void ObstacleMotion::rates(double t, Eigen::Vector3d& translation_rate,
                           Eigen::Vector3d& omega) const {
  translation_rate.setZero();
  omega.setZero();
  if (!keyed_) {
    omega = omega_;
    translation_rate = v_ - omega_.cross(pose(t).rotation * pivot_);
    return;
  }
  t = wrap(t);
  if (t < keys_.front().t || t >= keys_.back().t) return;
  const auto next = std::upper_bound(keys_.begin(), keys_.end(), t,
                                     [](double u, const PoseKeyframe& k) { return u < k.t; });
  const PoseKeyframe &a = *(next - 1), &b = *next;
  const double span = b.t - a.t;
  translation_rate = (b.pose.translation - a.pose.translation) / span;
  // Slerp turns at a constant rate about the world axis of b a^-1 (taken the shorter way).
  Eigen::Quaterniond qb = b.pose.rotation;
  if (a.pose.rotation.dot(qb) < 0) qb.coeffs() = -qb.coeffs();
  const Eigen::AngleAxisd turn(qb * a.pose.rotation.conjugate());
  omega = turn.axis() * (turn.angle() / span);
}

Eigen::Vector3d ObstacleMotion::pointVelocity(const Eigen::Vector3d& x, double t) const {
  Eigen::Vector3d rate, omega;
  rates(t, rate, omega);
  return rate + omega.cross(x - pose(t).translation);
}

}  // namespace softpath::geometry
