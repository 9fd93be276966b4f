#pragma once
// Contact of an open rod's segments (core/Rod.h), after the node stages of ContactResolver:
//  1. capsules: every segment is a capsule of the rod's radius r. Of the points along it, no
//     farther apart than r / 2, the one deepest within r of an obstacle (or inside one) pushes
//     the segment's two nodes out along the obstacle's normal until it is at r, weighted by where
//     it lies between them (as a face's nodes are weighted by barycentric coordinates), and they
//     lose their inward velocity; a few passes over the segments;
//  2. crossings: a segment that still meets an obstacle triangle has passed through a wall
//     between its nodes within the step (a thin plate, an edge), where no node entered it: its
//     nodes go back to where they started the step, at rest, and so on for the segments next to
//     them until no segment meets an obstacle (the step's start met none).
#include <Eigen/Core>

#include "core/SpringNetwork.h"
#include "geometry/ObstacleSet.h"

namespace softpath::solvers {

struct RodContactStats {
  int capsule_pushes = 0;    // segments pushed out to the capsule's radius (over the passes)
  int restored_nodes = 0;    // nodes sent back to the step's start by a crossing segment
  double capsule_depth = 0;  // deepest capsule point inside an obstacle after resolution
  double min_clearance = 0;  // smallest distance of a segment's axis to an obstacle (inf: none)
};

// `tolerance`: contact.tolerance; samples within r + tolerance count as touching.
RodContactStats resolveRodSegments(const geometry::ObstacleSet& obstacles,
                                   const core::SpringNetwork& rod, double tolerance,
                                   const Eigen::VectorXd& X_prev, Eigen::VectorXd& X,
                                   Eigen::VectorXd& V);

// How deep the rod's capsules reach into the obstacles at X (r - distance of the deepest sample
// point of a segment's axis, r + depth for a point inside; 0 when clear), for frames.
double rodCapsuleDepth(const geometry::ObstacleSet& obstacles, const core::SpringNetwork& rod,
                       const Eigen::VectorXd& X);

}  // namespace softpath::solvers
