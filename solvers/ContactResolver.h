#pragma once
// The hard non-penetration constraint (paper V.D), enforced after every integration step:
//  1. continuous collision of each node's motion in the step: a node whose path enters an
//     obstacle stops at the entry point and slides on along the tangent plane (catches fast
//     motion through thin walls, where a discrete test would tunnel);
//  2. any node still inside an obstacle is projected to the nearest surface point through which
//     it leaves every part; nodes inside or within contact.tolerance lose the normal velocity
//     component that points into the obstacle (frictionless contact);
//  3. obstacle features: every obstacle vertex, and points sampled along sharp edges at half
//     the robot's edge length, that poke through a robot face push that face's nodes back
//     (weighted by barycentric coordinates), so that obstacle edges cannot cut between nodes;
//  4. an open rod's segments, as capsules of its radius, and no segment through a wall between
//     its nodes (solvers/RodContact.h).
#include <Eigen/Core>
#include <array>
#include <memory>
#include <vector>

#include "core/SpringNetwork.h"
#include "geometry/ObstacleMotion.h"
#include "geometry/ObstacleSet.h"

namespace softpath::solvers {

// A node on or near an obstacle after resolution: it must stay on the outer side of the plane
// through `point` with normal `normal` (the linearised non-penetration constraint).
struct NodeContact {
  int node = -1;
  Eigen::Vector3d point, normal;
  // resolve() only: the normal along which the node's inward velocity was removed (`normal`,
  // turned at rounded convex edges), and the speed removed along it in the step: m times it over
  // the step is the normal force the contact exerted, which friction takes (solvers/Friction.h).
  Eigen::Vector3d velocity_normal = Eigen::Vector3d::Zero();
  double removed_speed = 0;
  Eigen::Vector3d surface_velocity = Eigen::Vector3d::Zero();  // the obstacle's, at `point`
};

// An obstacle feature point (a sharp vertex, or a sample along a sharp edge) at or near a robot
// face: it must stay on the outer side of the face, whose point closest to it is
// sum_k bary[k] x_nodes[k].
struct FaceContact {
  std::array<int, 3> nodes;
  Eigen::Vector3d bary, point, normal;  // normal: the face's, out of the robot
};

struct ContactStats {
  int nodes_in_contact = 0;        // inside or within tolerance after the step
  int swept_entries = 0;           // nodes stopped by the continuous test
  int projections = 0;             // nodes projected out
  int feature_pushes = 0;          // obstacle feature points pushed out of the robot
  double node_penetration = 0;     // deepest node (rods: capsule) inside an obstacle after it
  double feature_penetration = 0;  // deepest obstacle feature inside the robot after resolution
  int capsule_pushes = 0;          // rods: points of a segment pushed out to the rod's radius
  int restored_nodes = 0;          // rods: nodes sent back by a segment through an obstacle
  double min_clearance = 0;        // smallest node distance to an obstacle (inf: none near)
};

class MovingContact;

class ContactResolver {
 public:
  ContactResolver(const geometry::ObstacleSet& obstacles, const core::SpringNetwork& robot,
                  double tolerance);
  ~ContactResolver();

  double tolerance() const { return tolerance_; }
  // The nodes inside or within tolerance of an obstacle in the last resolve().
  const std::vector<NodeContact>& contacts() const;
  // With setReportNearby(true) (off by default, so that nothing is gathered for nobody), where
  // the next step may make contact, after the last resolve():
  // the nodes within a rest edge length of an obstacle, each with the tangent plane at its
  // closest obstacle point,
  const std::vector<NodeContact>& nearby() const;
  // and the obstacle features within a rest edge length of a robot face (or through it), each
  // with that face.
  const std::vector<FaceContact>& nearbyFeatures() const;
  void setReportNearby(bool report);
  // A moving obstacle (solvers/MovingContact.h), resolved after the static ones at the step's
  // times; it must outlive the resolver.
  void addMoving(const geometry::MovingObstacle& obstacle);
  // X_prev: node positions at the start of the step, time t_prev (outside every obstacle); X, V:
  // after the integrator, at time t, corrected in place. The times only place moving obstacles.
  ContactStats resolve(const Eigen::VectorXd& X_prev, Eigen::VectorXd& X, Eigen::VectorXd& V,
                       double t_prev = 0, double t = 0);

  // Independent measurements of a configuration at time t (used for frames read back and for
  // tests).
  double nodePenetration(const Eigen::VectorXd& X, double t = 0) const;
  double featurePenetration(const Eigen::VectorXd& X, double t = 0) const;
  int numFeaturePoints() const;

 private:
  ContactStats resolveStatic(const Eigen::VectorXd& X_prev, Eigen::VectorXd& X, Eigen::VectorXd& V);
  double staticFeaturePenetration(const Eigen::VectorXd& X) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double tolerance_;
  std::unique_ptr<MovingContact> moving_;
};

}  // namespace softpath::solvers
