// The OMPL roadmap builders: prm, prm_star and lazy_prm over a 3D point robot.
//
// Determinism: each build's space (OmplPointSpace.cpp) hands out state samplers seeded from the
// build seed in allocation order; the samplers are the only randomness that reaches the roadmap
// (the nearest-neighbour structure's own RNG only shapes its tree, its k-nearest answers are
// exact). The valid state samplers of roadmap.sampler draw through those state samplers too. Growth
// runs in the calling thread (growRoadmap, never solve) until a milestone count is reached, so the
// roadmap depends on time only when roadmap.max_time_s runs out first.
//
// Export reads the planners' boost graphs rather than getPlannerData(), which in OMPL 1.5 drops
// the milestones that have no edge; the graphs also keep the sampling order of the milestones.
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/ValidStateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/planners/prm/ConnectionStrategy.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <memory>

#include "core/Error.h"
#include "core/Stopwatch.h"
#include "planning/RoadmapBuilder.h"

namespace softpath::planning {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// Defined in MilestoneSamplers.cpp and MedialRetraction.cpp.
ob::ValidStateSamplerAllocator milestoneSamplerAllocator(const std::string& name, double distance);
ob::ValidStateSamplerAllocator retractingSamplerAllocator(ob::ValidStateSamplerAllocator inner,
                                                          const geometry::ObstacleSet& obstacles,
                                                          const Eigen::AlignedBox3d& workspace,
                                                          double max_clearance);
// Defined in OmplPointSpace.cpp.
Eigen::Vector3d toPoint(const ob::State* s);
ob::SpaceInformationPtr pointRobotSpace(
    const geometry::ObstacleSet& obstacles, const core::WorkspaceConfig& workspace,
    std::uint32_t seed, std::shared_ptr<unsigned long> draws,
    std::function<bool(const Eigen::Vector3d&, const Eigen::Vector3d&)> blocked = {});

namespace {

// LazyPRM grows only inside solve(), which needs a query; this exposes the growth step, with
// milestones restricted to free space (only links are lazy) and plain k-nearest connections.
class GrowableLazyPRM : public og::LazyPRM {
 public:
  using og::LazyPRM::LazyPRM;
  ~GrowableLazyPRM() override { freeMemory(); }  // OMPL 1.5's ~LazyPRM leaks the states

  void connectNearest(unsigned int k) { setConnectionStrategy(og::KStrategy<Vertex>(k, nn_)); }

  // Milestones from the space's valid state sampler (roadmap.sampler), as PRM draws them.
  void grow(const ob::PlannerTerminationCondition& ptc) {
    if (!valid_sampler_) valid_sampler_ = si_->allocValidStateSampler();
    ob::State* s = si_->allocState();
    while (!ptc)
      if (valid_sampler_->sample(s)) addMilestone(si_->cloneState(s));
    si_->freeState(s);
  }

  const Graph& roadmap() const { return g_; }

 private:
  ob::ValidStateSamplerPtr valid_sampler_;
};

using MilestoneFn = std::function<void(const Eigen::Vector3d&)>;
using LinkFn = std::function<void(int, int)>;

// Milestones in graph order (ids from 0), then every edge once, in insertion order.
template <class Graph, class StateTag>
void visitGraph(const Graph& g, StateTag tag, const MilestoneFn& milestone, const LinkFn& link) {
  const auto state = boost::get(tag, g);
  std::map<typename boost::graph_traits<Graph>::vertex_descriptor, int> index;
  typename boost::graph_traits<Graph>::vertex_iterator v, vend;
  for (boost::tie(v, vend) = boost::vertices(g); v != vend; ++v) {
    index.emplace(*v, static_cast<int>(index.size()));
    milestone(toPoint(state[*v]));
  }
  typename boost::graph_traits<Graph>::edge_iterator e, eend;
  for (boost::tie(e, eend) = boost::edges(g); e != eend; ++e) {
    const int a = index.at(boost::source(*e, g)), b = index.at(boost::target(*e, g));
    link(std::min(a, b), std::max(a, b));
  }
}

// What a build needs of an OMPL roadmap planner (set up, with its problem definition).
struct OmplPlanner {
  std::shared_ptr<ob::Planner> planner;
  std::function<void(const ob::PlannerTerminationCondition&)> grow;
  std::function<unsigned long()> milestones;
  std::function<void(const MilestoneFn&, const LinkFn&)> visit;
};
using MakePlanner = OmplPlanner (*)(const ob::SpaceInformationPtr&, const ob::ProblemDefinitionPtr&,
                                    const core::RoadmapConfig&);

template <class Prm>
OmplPlanner prmPlanner(std::shared_ptr<Prm> p, const ob::ProblemDefinitionPtr& pdef) {
  p->setProblemDefinition(pdef);
  p->setup();
  Prm* raw = p.get();
  return {p, [raw](const ob::PlannerTerminationCondition& ptc) { raw->growRoadmap(ptc); },
          [raw] { return raw->milestoneCount(); },
          [raw](const MilestoneFn& m, const LinkFn& l) {
            visitGraph(raw->getRoadmap(), typename Prm::vertex_state_t(), m, l);
          }};
}

OmplPlanner makePrm(const ob::SpaceInformationPtr& si, const ob::ProblemDefinitionPtr& pdef,
                    const core::RoadmapConfig& cfg) {
  auto p = std::make_shared<og::PRM>(si);
  p->setMaxNearestNeighbors(static_cast<unsigned int>(cfg.neighbors));
  return prmPlanner(p, pdef);
}

OmplPlanner makePrmStar(const ob::SpaceInformationPtr& si, const ob::ProblemDefinitionPtr& pdef,
                        const core::RoadmapConfig&) {
  return prmPlanner(std::make_shared<og::PRMstar>(si), pdef);
}

OmplPlanner makeLazyPrm(const ob::SpaceInformationPtr& si, const ob::ProblemDefinitionPtr& pdef,
                        const core::RoadmapConfig& cfg) {
  auto p = std::make_shared<GrowableLazyPRM>(si);
  p->setProblemDefinition(pdef);
  p->setRange(si->getMaximumExtent());  // unused by k-nearest; set so setup does not log it
  p->setup();  // creates the nearest-neighbour structure the strategy queries
  p->connectNearest(static_cast<unsigned int>(cfg.neighbors));
  GrowableLazyPRM* raw = p.get();
  return {p, [raw](const ob::PlannerTerminationCondition& ptc) { raw->grow(ptc); },
          [raw] { return raw->milestoneCount(); },
          [raw](const MilestoneFn& m, const LinkFn& l) {
            visitGraph(raw->roadmap(), og::LazyPRM::vertex_state_t(), m, l);
          }};
}

class OmplRoadmapBuilder final : public RoadmapBuilder {
 public:
  OmplRoadmapBuilder(MakePlanner make, bool lazy) : make_(make), lazy_(lazy) {}
  bool lazy() const override { return lazy_; }

 protected:
  RoadmapQuery doBuild(const geometry::ObstacleSet& obstacles,
                       const core::WorkspaceConfig& workspace, const core::RoadmapConfig& cfg,
                       const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                       std::uint32_t seed, Roadmap& out, const StopRequest& stop) override;

 private:
  void exportRoadmap(const OmplPlanner& planner, const geometry::ObstacleSet& obstacles,
                     const core::WorkspaceConfig& workspace, const core::RoadmapConfig& cfg,
                     Roadmap& out) const;
  // The exported roadmap with start and goal; empty but for them when stopped.
  RoadmapQuery queryRoadmap(const OmplPlanner& planner, const geometry::ObstacleSet& obstacles,
                            const core::WorkspaceConfig& workspace, const core::RoadmapConfig& cfg,
                            const Eigen::Vector3d& start, const Eigen::Vector3d& goal, bool stopped,
                            Roadmap& out) const;

  MakePlanner make_;
  bool lazy_;
};

// roadmap.sampler's valid state samplers, retracted when roadmap.retract; `auto` distances
// fall back to fractions of the workspace diagonal when the caller did not resolve them.
ob::ValidStateSamplerAllocator milestoneSamplers(const geometry::ObstacleSet& obstacles,
                                                 const core::WorkspaceConfig& workspace,
                                                 const core::RoadmapConfig& cfg) {
  const double diagonal = (workspace.max - workspace.min).norm();
  const auto orAuto = [](double v, double fallback) { return core::isAuto(v) ? fallback : v; };
  ob::ValidStateSamplerAllocator samplers =
      milestoneSamplerAllocator(cfg.sampler, orAuto(cfg.sampler_distance, diagonal / 50));
  if (!cfg.retract) return samplers;
  return retractingSamplerAllocator(std::move(samplers), obstacles,
                                    Eigen::AlignedBox3d(workspace.min, workspace.max),
                                    orAuto(cfg.retract_distance, diagonal / 20));
}

RoadmapQuery OmplRoadmapBuilder::doBuild(const geometry::ObstacleSet& obstacles,
                                         const core::WorkspaceConfig& workspace,
                                         const core::RoadmapConfig& cfg,
                                         const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                                         std::uint32_t seed, Roadmap& out,
                                         const StopRequest& stop) {
  const auto t0 = std::chrono::steady_clock::now();
  auto si = pointRobotSpace(obstacles, workspace, seed, std::make_shared<unsigned long>(0));
  si->setValidStateSamplerAllocator(milestoneSamplers(obstacles, workspace, cfg));
  si->setup();
  OmplPlanner planner = make_(si, std::make_shared<ob::ProblemDefinition>(si), cfg);

  // The budget (roadmap.max_time_s, or the caller's stop), checked by OMPL between samples.
  bool stopped = false;
  const ob::PlannerTerminationCondition time_up =
      ob::timedPlannerTerminationCondition(cfg.max_time_s);
  const ob::PlannerTerminationCondition budget = ob::plannerOrTerminationCondition(
      time_up,
      ob::PlannerTerminationCondition([&] { return stopped = stopped || (stop && stop()); }));
  // Rounds check connectivity on plain lengths; clearance and squeeze weights are computed once,
  // at the end.
  core::RoadmapConfig unweighted = cfg;
  unweighted.clearance_weight = 0;
  unweighted.squeeze_weight = 0;
  const auto cap = static_cast<unsigned long>(cfg.max_milestones);
  auto target = static_cast<unsigned long>(cfg.milestones);
  RoadmapQuery q;
  for (;;) {
    planner.grow(ob::plannerOrTerminationCondition(
        budget, ob::PlannerTerminationCondition([&] { return planner.milestones() >= target; })));
    const bool reached = planner.milestones() >= target;
    q = queryRoadmap(planner, obstacles, workspace, unweighted, start, goal, stopped, out);
    if (q.connected || target >= cap || stopped) break;
    if (!reached || time_up()) {
      q.budget_exhausted = true;
      break;
    }
    // Not connected yet: grow by half again (the samples so far are kept), then re-export.
    target = std::min(cap, target + std::max(1ul, target / 2));
  }
  if (cfg.clearance_weight > 0 || cfg.squeeze_weight > 0) {
    const RoadmapQuery weighted =
        queryRoadmap(planner, obstacles, workspace, cfg, start, goal, stopped, out);
    q.connected = weighted.connected;
  }
  q.start_component = out.componentSize(q.start);
  q.goal_component = out.componentSize(q.goal);
  q.seconds = core::secondsSince(t0);
  return q;
}

RoadmapQuery OmplRoadmapBuilder::queryRoadmap(
    const OmplPlanner& planner, const geometry::ObstacleSet& obstacles,
    const core::WorkspaceConfig& workspace, const core::RoadmapConfig& cfg,
    const Eigen::Vector3d& start, const Eigen::Vector3d& goal, bool stopped, Roadmap& out) const {
  out = Roadmap();
  // Stopped: exporting could take long (and the run ends anyway); keep the query.
  if (!stopped) exportRoadmap(planner, obstacles, workspace, cfg, out);
  RoadmapQuery q = addQueryMilestones(obstacles, workspace, cfg, start, goal, out);
  q.stopped = stopped;
  return q;
}

void OmplRoadmapBuilder::exportRoadmap(const OmplPlanner& planner,
                                       const geometry::ObstacleSet& obstacles,
                                       const core::WorkspaceConfig& workspace,
                                       const core::RoadmapConfig& cfg, Roadmap& out) const {
  planner.visit(
      [&](const Eigen::Vector3d& p) { out.addMilestone(p, milestoneClearance(obstacles, cfg, p)); },
      [&](int a, int b) {
        out.addLink(a, b, linkWeight(obstacles, workspace, cfg, out.milestone(a), out.milestone(b)),
                    !lazy_);
      });
}

}  // namespace

// Registered in RoadmapBuilder.cpp.
std::unique_ptr<RoadmapBuilder> makeOmplPrmBuilder() {
  return std::make_unique<OmplRoadmapBuilder>(&makePrm, false);
}
std::unique_ptr<RoadmapBuilder> makeOmplPrmStarBuilder() {
  return std::make_unique<OmplRoadmapBuilder>(&makePrmStar, false);
}
std::unique_ptr<RoadmapBuilder> makeOmplLazyPrmBuilder() {
  return std::make_unique<OmplRoadmapBuilder>(&makeLazyPrm, true);
}

}  // namespace softpath::planning
