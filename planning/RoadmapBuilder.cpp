#include "planning/RoadmapBuilder.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "core/Error.h"
#include "core/Registry.h"
#include "planning/ConfigFields.h"
#include "planning/MilestoneSamplers.h"

namespace softpath::planning {

// Each factory is defined in its builder's own file.
std::unique_ptr<RoadmapBuilder> makeOmplPrmBuilder();
std::unique_ptr<RoadmapBuilder> makeOmplPrmStarBuilder();
std::unique_ptr<RoadmapBuilder> makeOmplLazyPrmBuilder();
std::unique_ptr<RoadmapBuilder> makeOmplRrtBuilder();
std::unique_ptr<RoadmapBuilder> makeOmplRrtConnectBuilder();
std::unique_ptr<RoadmapBuilder> makeOmplRrtStarBuilder();
std::unique_ptr<RoadmapBuilder> makeOmplBitStarBuilder();

namespace {

using Factory = std::unique_ptr<RoadmapBuilder> (*)();
const core::Registry<Factory>& registry() {
  static const core::Registry<Factory> r("roadmap.planner", "planner",
                                         {
                                             {"prm", makeOmplPrmBuilder},
                                             {"prm_star", makeOmplPrmStarBuilder},
                                             {"lazy_prm", makeOmplLazyPrmBuilder},
                                             {"rrt", makeOmplRrtBuilder},
                                             {"rrt_connect", makeOmplRrtConnectBuilder},
                                             {"rrt_star", makeOmplRrtStarBuilder},
                                             {"bit_star", makeOmplBitStarBuilder},
                                         });
  return r;
}

std::string format(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s << '(' << p.x() << ", " << p.y() << ", " << p.z() << ')';
  return s.str();
}

// Smallest clearance, as a fraction of the squeeze radius, that squeezeCost charges for: links
// that graze an obstacle cost at most 19 times the squeeze weight per unit length.
constexpr double kSqueezeFloor = 0.05;

// Obstacle-free distance, with "no obstacle at all" (infinite or NaN) as plain distance.
double finiteClearance(const geometry::ObstacleSet& obstacles, const Eigen::Vector3d& p) {
  const double c = obstacles.clearance(p);
  return std::isfinite(c) ? std::max(c, 0.0) : std::numeric_limits<double>::infinity();
}

}  // namespace

void checkQueryPoint(const geometry::ObstacleSet& obstacles, const core::WorkspaceConfig& workspace,
                     const Eigen::Vector3d& p, const std::string& key, const std::string& hint) {
  const std::string tail = hint.empty() ? "" : "; " + hint;
  if (!p.allFinite() || (p.array() < workspace.min.array()).any() ||
      (p.array() > workspace.max.array()).any())
    throw core::InputError(key + ": " + format(p) + " is outside the workspace " +
                           format(workspace.min) + " - " + format(workspace.max) + tail);
  if (obstacles.isInside(p))
    throw core::InputError(key + ": " + format(p) + " is inside an obstacle" + tail);
}

RoadmapQuery RoadmapBuilder::build(const geometry::ObstacleSet& obstacles,
                                   const core::WorkspaceConfig& workspace,
                                   const core::RoadmapConfig& cfg, const Eigen::Vector3d& start,
                                   const Eigen::Vector3d& goal, std::uint32_t seed, Roadmap& out,
                                   const StopRequest& stop) {
  if (!workspace.min.allFinite() || !workspace.max.allFinite() ||
      (workspace.min.array() >= workspace.max.array()).any())
    throw core::InputError("workspace: min " + format(workspace.min) + " must be below max " +
                           format(workspace.max) + " on every axis");
  core::checkFields(cfg, roadmapFields());  // the bounds the config loader applies
  if (cfg.max_milestones < cfg.milestones)
    throw core::InputError("roadmap.max_milestones: must be >= roadmap.milestones (" +
                           std::to_string(cfg.milestones) + "), got " +
                           std::to_string(cfg.max_milestones));
  checkMilestoneSampler(cfg.sampler);
  checkQueryPoint(obstacles, workspace, start, "robot.start");
  checkQueryPoint(obstacles, workspace, goal, "robot.goal");
  out = Roadmap();
  return doBuild(obstacles, workspace, cfg, start, goal, seed, out, stop);
}

std::unique_ptr<RoadmapBuilder> RoadmapBuilder::create(const std::string& name) {
  return registry().find(name)();
}

std::vector<std::string> RoadmapBuilder::names() { return registry().names(); }

double RoadmapBuilder::milestoneClearance(const geometry::ObstacleSet& obstacles,
                                          const core::RoadmapConfig& cfg,
                                          const Eigen::Vector3d& p) {
  return cfg.clearance_weight > 0 ? finiteClearance(obstacles, p) : 0.0;
}

double RoadmapBuilder::linkWeight(const geometry::ObstacleSet& obstacles,
                                  const core::WorkspaceConfig& workspace,
                                  const core::RoadmapConfig& cfg, const Milestone& a,
                                  const Milestone& b) {
  const double length = (a.position - b.position).norm();
  // An unresolved auto radius (a builder called without the robot) leaves the squeeze term out.
  const double squeeze_radius = core::isAuto(cfg.squeeze_radius) ? 0.0 : cfg.squeeze_radius;
  const double squeezed =
      length + squeezeCost(obstacles, a.position, b.position, squeeze_radius, cfg.squeeze_weight);
  if (cfg.clearance_weight <= 0) return squeezed;
  const double scale = (workspace.max - workspace.min).norm() / 100.0;
  double c = std::min(a.clearance, b.clearance);
  for (double t : {0.25, 0.5, 0.75})
    c = std::min(c, finiteClearance(obstacles, a.position + t * (b.position - a.position)));
  if (!std::isfinite(c)) return squeezed;
  return squeezed * (1.0 + cfg.clearance_weight * scale / (c + 1e-3 * scale));
}

double RoadmapBuilder::squeezeCost(const geometry::ObstacleSet& obstacles, const Eigen::Vector3d& a,
                                   const Eigen::Vector3d& b, double radius, double weight) {
  const double length = (b - a).norm();
  if (!(weight > 0) || !(radius > 0) || !(length > 0)) return 0;
  const Eigen::Vector3d dir = (b - a) / length;
  const double piece = radius / 2;
  double cost = 0;
  for (double s = 0; s < length;) {
    const double ds = std::min(piece, length - s);
    const double c = finiteClearance(obstacles, a + (s + 0.5 * ds) * dir);
    // Clearance is 1-Lipschitz: from the piece's middle on, the next c - radius stay clear.
    if (c - radius >= 0.5 * ds) {
      s += 0.5 * ds + (c - radius);
      continue;
    }
    // radius / c - 1: zero at the robot's size, 1 where the gap is half of it, and rising fast
    // as it closes (held finite by the floor at a twentieth of the radius).
    cost += std::max(0.0, radius / std::max(c, kSqueezeFloor * radius) - 1.0) * ds;
    s += ds;
  }
  return weight * cost;
}

RoadmapQuery RoadmapBuilder::addQueryMilestones(const geometry::ObstacleSet& obstacles,
                                                const core::WorkspaceConfig& workspace,
                                                const core::RoadmapConfig& cfg,
                                                const Eigen::Vector3d& start,
                                                const Eigen::Vector3d& goal, Roadmap& out) {
  const auto add = [&](const Eigen::Vector3d& p) {
    const int id = out.addMilestone(p, milestoneClearance(obstacles, cfg, p));
    // Nearest first, ties by id, so the links do not depend on anything but the roadmap.
    std::vector<int> order(id);
    std::iota(order.begin(), order.end(), 0);
    std::vector<double> d2(id);
    for (int i = 0; i < id; ++i) d2[i] = (out.milestone(i).position - p).squaredNorm();
    std::sort(order.begin(), order.end(),
              [&](int i, int j) { return d2[i] < d2[j] || (d2[i] == d2[j] && i < j); });
    int linked = 0;
    for (int j : order) {
      if (linked >= cfg.neighbors) break;
      if (obstacles.segmentCollides(p, out.milestone(j).position)) continue;
      out.addLink(id, j, linkWeight(obstacles, workspace, cfg, out.milestone(id), out.milestone(j)),
                  true);
      ++linked;
    }
    return id;
  };
  RoadmapQuery q;
  q.start = add(start);
  q.goal = add(goal);
  q.connected = out.connected(q.start, q.goal);
  return q;
}

}  // namespace softpath::planning
