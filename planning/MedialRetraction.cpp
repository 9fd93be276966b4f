#include "planning/MedialRetraction.h"

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/ValidStateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>

namespace softpath::planning {

Eigen::Vector3d retractTowardMedialAxis(const geometry::ObstacleSet& obstacles,
                                        const Eigen::AlignedBox3d& workspace,
                                        const Eigen::Vector3d& p, double max_clearance) {
  if (obstacles.empty() || !(max_clearance > 0)) return p;
  const auto closest = obstacles.proximity(p, std::numeric_limits<double>::infinity());
  if (!closest || closest->inside) return p;
  const double c0 = closest->distance;
  if (!(c0 < max_clearance) || !closest->normal.allFinite()) return p;
  const Eigen::Vector3d dir = closest->normal;  // from the surface toward p

  // Farthest useful step: the clearance target, then the workspace boundary.
  double t_max = max_clearance - c0;
  for (int a = 0; a < 3; ++a) {
    if (dir[a] > 0) t_max = std::min(t_max, (workspace.max()[a] - p[a]) / dir[a]);
    if (dir[a] < 0) t_max = std::min(t_max, (workspace.min()[a] - p[a]) / dir[a]);
  }
  if (!(t_max > 0)) return p;

  // Clearance is 1-Lipschitz, so it equals c0 + t on an interval [0, t*] of the ray and falls
  // behind after: bisect for t*, keeping the free side.
  const double slack = 1e-9 * max_clearance;
  const auto onRay = [&](double t) {
    return obstacles.surfaceDistance(p + t * dir) >= c0 + t - slack;
  };
  if (onRay(t_max)) return p + t_max * dir;
  double lo = 0, hi = t_max;
  while (hi - lo > max_clearance / 128) {
    const double mid = 0.5 * (lo + hi);
    (onRay(mid) ? lo : hi) = mid;
  }
  const Eigen::Vector3d q = p + lo * dir;
  return obstacles.isInside(q) ? p : q;  // never expected; kept free whatever the mesh
}

namespace {

namespace ob = ompl::base;

// Wraps the configured sampler: every milestone it draws is retracted before PRM links it.
class RetractingSampler final : public ob::ValidStateSampler {
 public:
  RetractingSampler(const ob::SpaceInformation* si, ob::ValidStateSamplerPtr inner,
                    const geometry::ObstacleSet& obstacles, const Eigen::AlignedBox3d& workspace,
                    double max_clearance)
      : ob::ValidStateSampler(si),
        inner_(std::move(inner)),
        obstacles_(obstacles),
        workspace_(workspace),
        max_clearance_(max_clearance) {
    name_ = "retracting_" + inner_->getName();
  }

  bool sample(ob::State* state) override { return inner_->sample(state) && retract(state); }
  bool sampleNear(ob::State* state, const ob::State* near, double distance) override {
    return inner_->sampleNear(state, near, distance) && retract(state);
  }

 private:
  bool retract(ob::State* state) const {
    double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    const Eigen::Vector3d q = retractTowardMedialAxis(
        obstacles_, workspace_, Eigen::Vector3d(v[0], v[1], v[2]), max_clearance_);
    for (int a = 0; a < 3; ++a) v[a] = q[a];
    return true;
  }

  ob::ValidStateSamplerPtr inner_;
  const geometry::ObstacleSet& obstacles_;
  Eigen::AlignedBox3d workspace_;
  double max_clearance_;
};

}  // namespace

// Used by OmplRoadmapBuilders.cpp: `inner`'s samplers, retracted.
ob::ValidStateSamplerAllocator retractingSamplerAllocator(ob::ValidStateSamplerAllocator inner,
                                                          const geometry::ObstacleSet& obstacles,
                                                          const Eigen::AlignedBox3d& workspace,
                                                          double max_clearance) {
  return [inner = std::move(inner), &obstacles, workspace,
          max_clearance](const ob::SpaceInformation* si) {
    return std::make_shared<RetractingSampler>(si, inner(si), obstacles, workspace, max_clearance);
  };
}

}  // namespace softpath::planning
