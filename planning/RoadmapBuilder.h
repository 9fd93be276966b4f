#pragma once
// Extension point: builds the point-robot roadmap over the workspace box. Implementations are
// registered by config name (roadmap.planner): prm, prm_star, lazy_prm (OMPL inside the .cpp).
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/Config.h"
#include "geometry/ObstacleSet.h"
#include "planning/Roadmap.h"

namespace softpath::planning {

struct RoadmapQuery {
  int start = -1, goal = -1;  // milestone ids of the start and goal in the roadmap
  bool connected = false;     // a path exists between them (for lazy planners: before lazy checks)
  bool stopped = false;  // `stop` ended the growth early: the roadmap is what was sampled by then
  // roadmap.max_time_s ran out before start and goal connected; the roadmap is what was grown.
  bool budget_exhausted = false;
  double seconds = 0;  // wall time of the build
  int start_component = 0,
      goal_component = 0;  // milestones joined to start / goal, themselves included
};

// Asked between samples whether to stop growing (an interrupt, or the run's wall-clock budget).
using StopRequest = std::function<bool()>;

// The one check of a start or goal point, for the experiment's setup and the roadmap build:
// throws core::InputError "KEY: (x, y, z) is outside the workspace ..." or "... is inside an
// obstacle", followed by "; HINT" when a hint is given.
void checkQueryPoint(const geometry::ObstacleSet& obstacles, const core::WorkspaceConfig& workspace,
                     const Eigen::Vector3d& p, const std::string& key,
                     const std::string& hint = "");

class RoadmapBuilder {
 public:
  virtual ~RoadmapBuilder() = default;
  // Samples cfg.milestones milestones in the free part of `workspace` with cfg.sampler (moved
  // toward the medial axis when cfg.retract), links each to its neighbours with exact segment
  // tests (unless lazy), adds start and goal as milestones linked to their nearest visible
  // milestones, and keeps growing by half again while start and goal are not connected, until
  // cfg.max_milestones or cfg.max_time_s (budget_exhausted = true). Deterministic for a given
  // seed whenever it ends on a milestone count. When `stop` says so, growth ends early and start
  // and goal are still added to what was sampled (stopped = true). `auto` sampler_distance and
  // retract_distance fall back to the workspace diagonal / 50 and / 20 (callers that know the
  // robot resolve them first).
  RoadmapQuery build(const geometry::ObstacleSet& obstacles, const core::WorkspaceConfig& workspace,
                     const core::RoadmapConfig& cfg, const Eigen::Vector3d& start,
                     const Eigen::Vector3d& goal, std::uint32_t seed, Roadmap& out,
                     const StopRequest& stop = {});
  virtual bool lazy() const { return false; }

  static std::unique_ptr<RoadmapBuilder> create(const std::string& name);  // throws InputError
  static std::vector<std::string> names();

 protected:
  virtual RoadmapQuery doBuild(const geometry::ObstacleSet& obstacles,
                               const core::WorkspaceConfig& workspace,
                               const core::RoadmapConfig& cfg, const Eigen::Vector3d& start,
                               const Eigen::Vector3d& goal, std::uint32_t seed, Roadmap& out,
                               const StopRequest& stop) = 0;

  // Steps shared by implementations.
  // Milestone::clearance for a new milestone at p: the obstacle distance when
  // cfg.clearance_weight > 0 (infinite without obstacles), else 0.
  static double milestoneClearance(const geometry::ObstacleSet& obstacles,
                                   const core::RoadmapConfig& cfg, const Eigen::Vector3d& p);
  // Link weight between two milestones whose clearances are filled (formula at Link::weight).
  // Public for its tests.
 public:
  static double linkWeight(const geometry::ObstacleSet& obstacles,
                           const core::WorkspaceConfig& workspace, const core::RoadmapConfig& cfg,
                           const Milestone& a, const Milestone& b);
  // The squeeze term of a link's weight: weight times the integral over the segment ab of
  // max(0, radius / c - 1), c the obstacle clearance (at least radius / 20), by the midpoint
  // rule on pieces of
  // radius / 2; where the clearance at a piece's middle shows a stretch to be at least radius
  // away (clearance changes no faster than distance), the stretch is skipped. 0 when weight or
  // radius is 0.
  static double squeezeCost(const geometry::ObstacleSet& obstacles, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b, double radius, double weight);

 protected:
  // Adds start, then goal, as milestones, each linked (exactly checked) to its cfg.neighbors
  // nearest milestones with a collision-free segment; connected is over usable links.
  static RoadmapQuery addQueryMilestones(const geometry::ObstacleSet& obstacles,
                                         const core::WorkspaceConfig& workspace,
                                         const core::RoadmapConfig& cfg,
                                         const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                                         Roadmap& out);
};

}  // namespace softpath::planning
