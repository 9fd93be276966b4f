#include "solvers/MovingContact.h"

#include <algorithm>

namespace softpath::solvers {

MovingContact::MovingContact(const core::SpringNetwork& robot, double tolerance)
    : robot_(robot), tolerance_(tolerance) {}

MovingContact::~MovingContact() = default;

void MovingContact::add(const geometry::MovingObstacle& obstacle) {
  bodies_.push_back(
      {&obstacle, std::make_unique<ContactResolver>(obstacle.rest, robot_, tolerance_)});
}

void MovingContact::toRest(const geometry::RigidPose& pose, const Eigen::VectorXd& X,
                           Eigen::VectorXd& out) const {
  out.resize(X.size());
  for (int i = 0; i < robot_.numNodes(); ++i)
    out.segment<3>(3 * i) = pose.applyInverse(X.segment<3>(3 * i));
}

void MovingContact::resolve(const Eigen::VectorXd& X_prev, Eigen::VectorXd& X, Eigen::VectorXd& V,
                            double t_prev, double t, bool report_nearby, ContactStats& stats,
                            std::vector<NodeContact>& contacts, std::vector<NodeContact>& nearby,
                            std::vector<FaceContact>& nearby_features) {
  const int n = robot_.numNodes();
  for (Body& body : bodies_) {
    const geometry::ObstacleMotion& motion = body.obstacle->motion;
    const geometry::RigidPose before = motion.pose(t_prev), now = motion.pose(t);
    const Eigen::Matrix3d R = now.rotation.toRotationMatrix();
    toRest(before, X_prev, xp_);
    toRest(now, X, x_);
    v_.resize(V.size());
    for (int i = 0; i < n; ++i)
      v_.segment<3>(3 * i) =
          R.transpose() * (V.segment<3>(3 * i) - motion.pointVelocity(X.segment<3>(3 * i), t));
    x0_ = x_;
    v0_ = v_;
    body.resolver->setReportNearby(report_nearby);
    const ContactStats s = body.resolver->resolve(xp_, x_, v_);
    // Only the nodes the obstacle moved come back through the transform: the others keep their
    // bits, so a moving obstacle far away leaves the step as it was.
    for (int i = 0; i < n; ++i) {
      const bool moved = x_.segment<3>(3 * i) != x0_.segment<3>(3 * i);
      if (!moved && v_.segment<3>(3 * i) == v0_.segment<3>(3 * i)) continue;
      if (moved) X.segment<3>(3 * i) = now.apply(x_.segment<3>(3 * i));
      V.segment<3>(3 * i) = R * v_.segment<3>(3 * i) + motion.pointVelocity(X.segment<3>(3 * i), t);
    }
    stats.nodes_in_contact += s.nodes_in_contact;
    stats.swept_entries += s.swept_entries;
    stats.projections += s.projections;
    stats.feature_pushes += s.feature_pushes;
    stats.node_penetration = std::max(stats.node_penetration, s.node_penetration);
    stats.feature_penetration = std::max(stats.feature_penetration, s.feature_penetration);
    stats.min_clearance = std::min(stats.min_clearance, s.min_clearance);
    auto toWorld = [&](NodeContact c) {
      c.point = now.apply(c.point);
      c.surface_velocity = motion.pointVelocity(c.point, t);
      c.normal = R * c.normal;
      c.velocity_normal = R * c.velocity_normal;
      return c;
    };
    for (const NodeContact& c : body.resolver->contacts()) contacts.push_back(toWorld(c));
    for (const NodeContact& c : body.resolver->nearby()) nearby.push_back(toWorld(c));
    for (FaceContact f : body.resolver->nearbyFeatures()) {
      f.point = now.apply(f.point);
      f.normal = R * f.normal;
      nearby_features.push_back(f);
    }
  }
}

double MovingContact::worstInRest(
    const Eigen::VectorXd& X, double t,
    const std::function<double(const ContactResolver&, const Eigen::VectorXd&)>& measure) const {
  double worst = 0;
  Eigen::VectorXd rest;
  for (const Body& body : bodies_) {
    toRest(body.obstacle->motion.pose(t), X, rest);
    worst = std::max(worst, measure(*body.resolver, rest));
  }
  return worst;
}

double MovingContact::nodePenetration(const Eigen::VectorXd& X, double t) const {
  return worstInRest(X, t, [](const ContactResolver& r, const Eigen::VectorXd& rest) {
    return r.nodePenetration(rest);
  });
}

double MovingContact::featurePenetration(const Eigen::VectorXd& X, double t) const {
  return worstInRest(X, t, [](const ContactResolver& r, const Eigen::VectorXd& rest) {
    return r.featurePenetration(rest);
  });
}

}  // namespace softpath::solvers
