#pragma once
// Centering of a path estimate in the free space (an elastic band, after Quinlan and Khatib,
// "Elastic Bands", ICRA 1993). A roadmap path for a point robot grazes obstacles and crosses
// openings off-centre and at a slant; the deformable robot following it presses sideways on the
// rims and is strained far more than a straight pass through the middle would strain it (the
// paper's "minimal energy path", section IV.A). The path is resampled and every interior point
// climbs the obstacle distance (a smoothed gradient, so that it settles on the medial axis of an
// opening rather than jittering across it) up to `influence`, held together by a contraction that
// keeps the path short and evenly spaced. Points stay in free space and every segment stays
// collision-free (exact tests), so the result is a valid path for the point robot.
#include <Eigen/Core>
#include <vector>

#include "geometry/ObstacleSet.h"

namespace softpath::planning {

struct CenteringParams {
  double spacing = 0.5;    // resampling distance (half the robot's radius)
  double influence = 1.5;  // obstacles nearer than this push the path away
  int max_iterations = 60;
};

struct CenteredPath {
  std::vector<Eigen::Vector3d> points;
  // For each point, the segment of the input polyline it came from (segment k joins input
  // vertices k and k+1; an input vertex belongs to the segment that ends at it, the first
  // point to segment 0).
  std::vector<int> segment;
  int iterations = 0;
};

// True when the segment ab is collision-free. da and db are the clearances of a and b (radii of
// free balls about them): when the two balls cover the segment no exact test is needed.
bool segmentFree(const geometry::ObstacleSet& obstacles, const Eigen::Vector3d& a, double da,
                 const Eigen::Vector3d& b, double db);

// The first and last points (the robot's position and the goal) do not move.
CenteredPath centerPath(const std::vector<Eigen::Vector3d>& path,
                        const geometry::ObstacleSet& obstacles, const CenteringParams& params);

}  // namespace softpath::planning
