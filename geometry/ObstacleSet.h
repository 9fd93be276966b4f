#pragma once
// The static rigid obstacles, merged into one triangle soup in world coordinates, with the
// queries the planner and the simulation need:
//  - inside tests by winding number (a union of closed parts that touch or overlap is valid:
//    the winding number counts how many parts hold the point; inside means >= 1),
//  - exact segment tests for roadmap links (FCL BVH of the triangles),
//  - per-step proximity for robot nodes through a uniform grid of triangles with exact
//    point-triangle distances, cheap enough to run for every node at every step,
//  - first entry of a moving point (continuous collision of a node's motion in one step),
//  - sharp feature edges and vertices, for obstacle features poking into the robot.
// FCL stays inside ObstacleSet.cpp.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/TriangleMesh.h"

namespace softpath::geometry {

// The closest point of the obstacle surface to a query point.
struct SurfaceProximity {
  Eigen::Vector3d point;   // closest point on the surface
  Eigen::Vector3d normal;  // unit, pointing out of the obstacle at `point` (from the query point
                           // toward outside when inside; from the surface to the query otherwise)
  double distance = 0;     // unsigned distance from the query point to `point`
  bool inside = false;     // the query point is inside an obstacle
  int triangle = -1;
};

// Where a moving point a -> b first enters an obstacle.
struct SurfaceHit {
  double t = 0;  // a + t (b - a), t in [0, 1]
  Eigen::Vector3d point;
  Eigen::Vector3d normal;  // outward unit normal of the entered triangle
  int triangle = -1;
};

class ObstacleSet {
 public:
  ObstacleSet();
  ~ObstacleSet();
  ObstacleSet(ObstacleSet&&) noexcept;
  ObstacleSet& operator=(ObstacleSet&&) noexcept;

  // Adds a part in world coordinates. Call before finalize().
  void add(const core::TriangleMesh& mesh);
  // Builds the acceleration structures. `cell_size` is the grid cell edge (the robot's longest
  // rest edge is the paper's choice); proximity queries are exact up to `margin` from a point.
  void finalize(double cell_size, double margin);

  bool empty() const;
  int numTriangles() const;
  const core::TriangleMesh& merged() const;  // all parts, as added
  // True when every directed edge is matched by its reverse (a union of closed surfaces);
  // otherwise inside tests report false and only distances are meaningful.
  bool closed() const;
  Eigen::AlignedBox3d bounds() const;

  // Winding number of the surface about p (number of parts that contain p, for closed parts).
  int windingNumber(const Eigen::Vector3d& p) const;
  bool isInside(const Eigen::Vector3d& p) const;
  // Exact: true if the closed segment a-b touches any obstacle triangle or lies inside one.
  bool segmentCollides(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;
  // Distance from p to the obstacle surface (0 when inside); for clearance weights.
  double clearance(const Eigen::Vector3d& p) const;
  // Unsigned distance from p to the obstacle surface, inside or not (no inside test: cheaper).
  double surfaceDistance(const Eigen::Vector3d& p) const;

  // Per-step query: the closest surface point if it is within max_distance (<= margin) of p,
  // or p is inside an obstacle (then the closest surface point through which p leaves to the
  // outside of every part, however far).
  std::optional<SurfaceProximity> proximity(const Eigen::Vector3d& p, double max_distance) const;
  // First crossing of the segment a -> b from the outside of a triangle to its inside.
  std::optional<SurfaceHit> firstEntry(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;

  // Sharp features (isSharpDihedral in ObstacleFeatures.h, or boundary) inside `box`: vertex ids
  // and edges (vertex id pairs) of merged(). Used to keep obstacle features out of the robot.
  void sharpFeaturesIn(const Eigen::AlignedBox3d& box, std::vector<int>& vertices,
                       std::vector<std::pair<int, int>>& edges) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace softpath::geometry
