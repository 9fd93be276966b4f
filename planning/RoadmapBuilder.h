#pragma once
// Extension point: builds the point-robot roadmap over the workspace box. Implementations are
// registered by config name (roadmap.planner): the roadmaps prm, prm_star, lazy_prm and the trees
// rrt, rrt_connect, rrt_star, bit_star (OMPL inside OmplRoadmapBuilders.cpp and
// OmplTreeBuilders.cpp). A tree is a roadmap too: its vertices are milestones, its edges links.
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

// What the path query asks of a builder when pruning left no path to the goal.
struct RegrowRequest {
  int from = -1, goal = -1;               // the last valid milestone, the goal's milestone
  std::vector<Eigen::Vector3d> failures;  // the robot's centroid where each pruned link failed
  double avoid_radius = 0;                // new links keep this far from every failure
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
  // robot resolve them first). Tree planners grow a tree from start toward goal instead
  // (OmplTreeBuilders.cpp): cfg.sampler, retract and neighbors are the PRM family's, and
  // cfg.milestones is the samples rrt_star and bit_star draw before they stop improving.
  RoadmapQuery build(const geometry::ObstacleSet& obstacles, const core::WorkspaceConfig& workspace,
                     const core::RoadmapConfig& cfg, const Eigen::Vector3d& start,
                     const Eigen::Vector3d& goal, std::uint32_t seed, Roadmap& out,
                     const StopRequest& stop = {});
  virtual bool lazy() const { return false; }
  // Tree planners (rrt, rrt_connect, rrt_star, bit_star): after pruning left no path from
  // request.from to request.goal in `roadmap` (the one build filled), a new tree is grown from
  // request.from toward the goal, seeded from the build seed and the regrowth's number, with
  // roadmap.max_time_s and `stop` as its budget; its links keep request.avoid_radius from every
  // failure (a link out of request.from may start nearer if it leads away) and no pruned link is
  // added again. Returns the links added to `roadmap`. The PRM family grows nothing here (0):
  // their roadmap was grown until start and goal connected, and a pruned path that leaves none
  // ends the run as no_path, as in the paper.
  virtual bool regrows() const { return false; }
  virtual int regrow(Roadmap& /*roadmap*/, const RegrowRequest& /*request*/,
                     const StopRequest& /*stop*/ = {}) {
    return 0;
  }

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
