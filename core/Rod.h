#pragma once
// An open robot: a straight rod of `segments` equal segments from `base` along `direction`, its
// mass spread over the nodes by Voronoi length (half of each adjacent segment), so that a node's
// mass, like its hinge's bending stiffness, stands for the same stretch of rod at any segment
// count. The network (core/SpringNetwork.h) carries its stretch springs and bending hinges.
#include <Eigen/Core>

#include "core/SpringNetwork.h"

namespace softpath::core {

struct RodParams {
  Eigen::Vector3d base = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // normalised by the builders
  double length = 1.0;
  int segments = 20;
  double mass = 1.0;  // total
  RodMaterial material;
};

// The nodes base + (i / segments) length direction, i = 0 .. segments (3 (segments + 1)).
Eigen::VectorXd rodRestPositions(const RodParams& p);
// mass * (Voronoi length of node i) / length: interior nodes a segment's share, the two ends half.
Eigen::VectorXd rodVoronoiMasses(const RodParams& p);
// The rod's network; throws std::invalid_argument for a non-positive length, mass, stiffness or
// radius, fewer than 2 segments or a zero direction.
SpringNetwork makeRod(const RodParams& p);

}  // namespace softpath::core
