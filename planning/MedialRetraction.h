#pragma once
// Retraction of roadmap milestones toward the medial axis of the free space (MAPRM, Wilmarth,
// Amato, Stiller 1999), so that a milestone sampled next to a wall does not make every link out
// of it graze that wall. The OMPL valid state sampler that applies it stays in the .cpp.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "geometry/ObstacleSet.h"

namespace softpath::planning {

// Moves the free point p along the ray from its closest obstacle point through p (the clearance
// gradient) for as long as the clearance grows as fast as the distance moved, that is until a
// second obstacle point is as near (the medial axis), the clearance reaches `max_clearance`, or
// the ray leaves `workspace`. Every point of the ray up to there is free (the ball of its
// clearance holds p), so the result is free. p itself when it is inside an obstacle, already
// `max_clearance` away, or there are no obstacles. The medial axis is found to within
// max_clearance / 128.
Eigen::Vector3d retractTowardMedialAxis(const geometry::ObstacleSet& obstacles,
                                        const Eigen::AlignedBox3d& workspace,
                                        const Eigen::Vector3d& p, double max_clearance);

}  // namespace softpath::planning
