#pragma once
// Scenes of axis-aligned boxes for the roadmap and tree builder tests, whose milestones,
// distances and links can be checked analytically, independently of ObstacleSet; and the
// comparison of two roadmaps for the determinism tests.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "core/Config.h"
#include "geometry/ObstacleSet.h"
#include "geometry/Primitives.h"
#include "planning/Roadmap.h"

namespace softpath::test_support {

struct Box {
  Eigen::Vector3d min, max;
};

// The closed segment a-b meets the open box (slab test): touching a face does not count.
inline bool segmentEntersBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Box& box) {
  double lo = 0, hi = 1;
  for (int k = 0; k < 3; ++k) {
    const double d = b[k] - a[k];
    if (std::abs(d) < 1e-15) {
      if (a[k] <= box.min[k] || a[k] >= box.max[k]) return false;
      continue;
    }
    double t0 = (box.min[k] - a[k]) / d, t1 = (box.max[k] - a[k]) / d;
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0);
    hi = std::min(hi, t1);
  }
  return lo < hi;
}

struct BoxScene {
  std::vector<Box> boxes;
  geometry::ObstacleSet obstacles;
  core::WorkspaceConfig workspace;
  Eigen::Vector3d start, goal;

  BoxScene(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, std::vector<Box> parts,
           const Eigen::Vector3d& s, const Eigen::Vector3d& g)
      : boxes(std::move(parts)), start(s), goal(g) {
    workspace.min = lo;
    workspace.max = hi;
    for (const Box& b : boxes) obstacles.add(geometry::box(b.min, b.max));
    obstacles.finalize(0.5, 1.0);
  }
  bool insideSolid(const Eigen::Vector3d& p) const {
    return std::any_of(boxes.begin(), boxes.end(), [&](const Box& b) {
      return (p.array() > b.min.array()).all() && (p.array() < b.max.array()).all();
    });
  }
  double distanceToSolids(const Eigen::Vector3d& p) const {
    double d = std::numeric_limits<double>::infinity();
    for (const Box& b : boxes) d = std::min(d, (p - p.cwiseMax(b.min).cwiseMin(b.max)).norm());
    return d;
  }
  bool segmentBlocked(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    return std::any_of(boxes.begin(), boxes.end(),
                       [&](const Box& box) { return segmentEntersBox(a, b, box); });
  }
};

// The goal inside a hollow box (six overlapping walls): never connected.
inline BoxScene sealedGoal() {
  return BoxScene(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(10),
                  {{{3, 3, 3}, {7, 7, 3.5}},
                   {{3, 3, 6.5}, {7, 7, 7}},
                   {{3, 3, 3}, {3.5, 7, 7}},
                   {{6.5, 3, 3}, {7, 7, 7}},
                   {{3, 3, 3}, {7, 3.5, 7}},
                   {{3, 6.5, 3}, {7, 7, 7}}},
                  {1, 1, 1}, {5, 5, 5});
}

// The same milestones in the same order and the same links with the same weights.
inline bool sameRoadmap(const planning::Roadmap& x, const planning::Roadmap& y) {
  if (x.numMilestones() != y.numMilestones() || x.numLinks() != y.numLinks()) return false;
  for (int i = 0; i < x.numMilestones(); ++i)
    if (x.milestone(i).position != y.milestone(i).position) return false;
  for (int i = 0; i < x.numLinks(); ++i)
    if (x.link(i).a != y.link(i).a || x.link(i).b != y.link(i).b ||
        x.link(i).weight != y.link(i).weight || x.link(i).checked != y.link(i).checked)
      return false;
  return true;
}

}  // namespace softpath::test_support
