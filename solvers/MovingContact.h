#pragma once
// Contact with moving rigid obstacles (geometry/ObstacleMotion.h), for ContactResolver: each
// obstacle has a resolver of its own built on its rest-frame surface. A step from t_prev to t
// takes the robot into the obstacle's frame (the start of the step at the pose of t_prev, its end
// at the pose of t, velocities relative to the obstacle's material point), resolves there as
// against a static obstacle, and takes the nodes it changed back. The swept test then follows the
// node's motion relative to the obstacle, so a wall sweeping over a node catches it, and the
// velocity that contact removes is the inward velocity relative to the obstacle.
#include <Eigen/Core>
#include <functional>
#include <memory>
#include <vector>

#include "core/SpringNetwork.h"
#include "geometry/ObstacleMotion.h"
#include "solvers/ContactResolver.h"

namespace softpath::solvers {

class MovingContact {
 public:
  MovingContact(const core::SpringNetwork& robot, double tolerance);
  ~MovingContact();
  void add(const geometry::MovingObstacle& obstacle);  // must outlive this
  bool empty() const { return bodies_.empty(); }

  // Resolves against every moving obstacle in turn, after the static ones: stats are merged into
  // `stats`, contacts (world frame) appended.
  void resolve(const Eigen::VectorXd& X_prev, Eigen::VectorXd& X, Eigen::VectorXd& V, double t_prev,
               double t, bool report_nearby, ContactStats& stats,
               std::vector<NodeContact>& contacts, std::vector<NodeContact>& nearby,
               std::vector<FaceContact>& nearby_features);
  double nodePenetration(const Eigen::VectorXd& X, double t) const;
  double featurePenetration(const Eigen::VectorXd& X, double t) const;

 private:
  struct Body {
    const geometry::MovingObstacle* obstacle;
    std::unique_ptr<ContactResolver> resolver;
  };
  // X at the obstacle's pose at t, in its rest frame.
  // The largest of `measure` over the obstacles, each on X taken into its frame at t.
  double worstInRest(
      const Eigen::VectorXd& X, double t,
      const std::function<double(const ContactResolver&, const Eigen::VectorXd&)>& measure) const;
  void toRest(const geometry::RigidPose& pose, const Eigen::VectorXd& X,
              Eigen::VectorXd& out) const;

  const core::SpringNetwork& robot_;
  double tolerance_;
  std::vector<Body> bodies_;
  Eigen::VectorXd xp_, x_, v_, x0_, v0_;  // per-step scratch in the rest frame
};

}  // namespace softpath::solvers
