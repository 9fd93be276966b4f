// The OMPL tree planners over a 3D point robot: rrt, rrt_connect, rrt_star and bit_star, and
// their regrowth from the last valid milestone after the path query pruned a link.
//
// A tree is exported as a Roadmap: its vertices are milestones, its edges links (every one
// checked by the exact segment test of OmplPointSpace.cpp), the start and the goal are the
// milestones at their exact positions. The trees draw uniform states from the build's seeded
// samplers (roadmap.sampler and roadmap.retract are the PRM family's: their valid state samplers
// are not what a tree extends toward); the planners' own RNG (the goal bias) is seeded from the
// build seed, and BIT*'s informed sampler draws from the seeded samplers too, so a tree depends
// only on the seed unless roadmap.max_time_s runs out. rrt and rrt_connect stop at their first
// solution; rrt_star and bit_star are anytime and go on improving it until they have drawn
// roadmap.milestones samples. Every tree stops at roadmap.max_milestones draws (the memory guard)
// and on the build's budget (max_time_s or the caller's stop).
#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/samplers/InformedStateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <memory>

#include "core/Stopwatch.h"
#include "planning/RoadmapBuilder.h"

namespace softpath::planning {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// Defined in OmplPointSpace.cpp.
Eigen::Vector3d toPoint(const ob::State* s);
std::uint32_t deriveSeed(std::uint32_t seed, std::uint32_t index);
ob::SpaceInformationPtr pointRobotSpace(
    const geometry::ObstacleSet& obstacles, const core::WorkspaceConfig& workspace,
    std::uint32_t seed, std::shared_ptr<unsigned long> draws,
    std::function<bool(const Eigen::Vector3d&, const Eigen::Vector3d&)> blocked = {});

namespace {

// The planner RNG's seed index, and the process-wide sequence's, apart from the samplers'
// (0, 1, ... in allocation order).
constexpr std::uint32_t kPlannerRngIndex = 0xffffffffu, kSequenceIndex = 0xfffffffeu;

// The goal-biased RRTs with their own RNG seeded from the build seed.
template <class Tree>
class SeededTree : public Tree {
 public:
  SeededTree(const ob::SpaceInformationPtr& si, std::uint32_t seed) : Tree(si) {
    this->rng_.setLocalSeed(deriveSeed(seed, kPlannerRngIndex));
  }
};

// BIT*'s informed sampler by rejection (as OMPL's RejectionInfSampler) over the space's seeded
// state samplers; OMPL's informed samplers draw from unseeded default samplers.
class SeededRejectionSampler : public ob::InformedSampler {
 public:
  SeededRejectionSampler(const ob::ProblemDefinitionPtr& pdef, unsigned int max_calls)
      : ob::InformedSampler(pdef, max_calls), base_(space_->allocStateSampler()) {}

  bool sampleUniform(ob::State* s, const ob::Cost& max_cost) override {
    for (unsigned int i = 0; i < numIters_; ++i) {
      base_->sampleUniform(s);
      if (opt_->isCostBetterThan(heuristicSolnCost(s), max_cost)) return true;
    }
    return false;
  }
  bool sampleUniform(ob::State* s, const ob::Cost& min_cost, const ob::Cost& max_cost) override {
    for (unsigned int i = 0; i < numIters_; ++i) {
      base_->sampleUniform(s);
      const ob::Cost c = heuristicSolnCost(s);
      if (opt_->isCostBetterThan(c, max_cost) && !opt_->isCostBetterThan(c, min_cost)) return true;
    }
    return false;
  }
  bool hasInformedMeasure() const override { return false; }
  double getInformedMeasure(const ob::Cost&) const override { return space_->getMeasure(); }

 private:
  ob::StateSamplerPtr base_;
};

class SeededPathLength : public ob::PathLengthOptimizationObjective {
 public:
  using ob::PathLengthOptimizationObjective::PathLengthOptimizationObjective;
  ob::InformedSamplerPtr allocInformedStateSampler(const ob::ProblemDefinitionPtr& pdef,
                                                   unsigned int max_calls) const override {
    return std::make_shared<SeededRejectionSampler>(pdef, max_calls);
  }
};

// A tree planner, and for the anytime ones whether they hold a solution yet (RRT* publishes
// its solution only when solve returns).
struct TreePlanner {
  ob::PlannerPtr planner;
  std::function<bool()> solved;  // empty: the planner stops at its first solution
};
using MakeTree = TreePlanner (*)(const ob::SpaceInformationPtr&, std::uint32_t seed);

TreePlanner makeRrt(const ob::SpaceInformationPtr& si, std::uint32_t seed) {
  return {std::make_shared<SeededTree<og::RRT>>(si, seed), {}};
}
TreePlanner makeRrtConnect(const ob::SpaceInformationPtr& si, std::uint32_t) {
  // RRT-Connect draws nothing but its samplers' states.
  return {std::make_shared<og::RRTConnect>(si), {}};
}
TreePlanner makeRrtStar(const ob::SpaceInformationPtr& si, std::uint32_t seed) {
  auto p = std::make_shared<SeededTree<og::RRTstar>>(si, seed);
  return {p, [raw = p.get()] { return std::isfinite(raw->bestCost().value()); }};
}
TreePlanner makeBitStar(const ob::SpaceInformationPtr& si, std::uint32_t) {
  // k-nearest, the default; samples through SeededPathLength's sampler.
  auto p = std::make_shared<og::BITstar>(si, "kBITstar");
  return {p, [raw = p.get()] { return std::isfinite(raw->bestCost().value()); }};
}

// A grown tree: vertex positions and edges (vertex indices), isolated vertices left out.
struct GrownTree {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::pair<int, int>> edges;
  bool stopped = false, time_up = false;
};

// What one growth needs besides the planner.
struct TreeProblem {
  const geometry::ObstacleSet* obstacles = nullptr;
  core::WorkspaceConfig workspace;
  core::RoadmapConfig cfg;
  Eigen::Vector3d start, goal;
  std::uint32_t seed = 0;
  std::function<bool(const Eigen::Vector3d&, const Eigen::Vector3d&)> blocked;  // {}: obstacles
};

// OMPL's planners announce their start and end at its Info level; a run prints its own summary.
class QuietOmpl {
 public:
  QuietOmpl() : level_(ompl::msg::getLogLevel()) {
    ompl::msg::setLogLevel(std::max(level_, ompl::msg::LOG_WARN));
  }
  ~QuietOmpl() { ompl::msg::setLogLevel(level_); }
  QuietOmpl(const QuietOmpl&) = delete;
  QuietOmpl& operator=(const QuietOmpl&) = delete;

 private:
  ompl::msg::LogLevel level_;
};

// The trees' nearest-neighbour structure (OMPL's GNAT) draws its pivots from an RNG seeded from
// OMPL's process-wide sequence, and the order it lists its states in is what the export, RRT*'s
// rewiring and BIT*'s batches follow (a linear scan would need no RNG, but took RRT past 10 s on
// the bug trap in 6 of 10 seeds). RNG::setSeed restarts that sequence (OMPL logs an error that
// RNGs made before keep theirs: a build makes its own after this). Deterministic as long as no
// other thread makes an OMPL RNG meanwhile.
void restartOmplSeeds(std::uint32_t seed) {
  const ompl::msg::LogLevel level = ompl::msg::getLogLevel();
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(deriveSeed(seed, kSequenceIndex) | 1u);  // 0 is refused
  ompl::msg::setLogLevel(level);
}

GrownTree growTree(MakeTree make, const TreeProblem& p, const StopRequest& stop) {
  const QuietOmpl quiet;
  restartOmplSeeds(p.seed);
  auto draws = std::make_shared<unsigned long>(0);
  const ob::SpaceInformationPtr si =
      pointRobotSpace(*p.obstacles, p.workspace, p.seed, draws, p.blocked);
  si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<ob::RealVectorStateSpace> s(si), g(si);
  for (int i = 0; i < 3; ++i) {
    s[i] = p.start[i];
    g[i] = p.goal[i];
  }
  pdef->setStartAndGoalStates(s, g);  // threshold: machine epsilon, so only the goal itself
  pdef->setOptimizationObjective(std::make_shared<SeededPathLength>(si));
  const TreePlanner tree = make(si, p.seed);
  const ob::PlannerPtr& planner = tree.planner;
  planner->setProblemDefinition(pdef);
  planner->setup();

  GrownTree out;
  const ob::PlannerTerminationCondition time_up =
      ob::timedPlannerTerminationCondition(p.cfg.max_time_s);
  const auto cap = static_cast<unsigned long>(p.cfg.max_milestones);
  const auto improve = static_cast<unsigned long>(p.cfg.milestones);
  planner->solve(ob::plannerOrTerminationCondition(
      time_up, ob::PlannerTerminationCondition([&] {
        out.stopped = out.stopped || (stop && stop());
        return out.stopped || *draws >= cap || (tree.solved && *draws >= improve && tree.solved());
      })));
  out.time_up = !pdef->hasExactSolution() && time_up();

  ob::PlannerData data(si);
  planner->getPlannerData(data);
  std::vector<int> index(data.numVertices(), -1);
  const auto vertex = [&](unsigned int v) {
    if (index[v] < 0) {
      index[v] = static_cast<int>(out.vertices.size());
      out.vertices.push_back(toPoint(data.getVertex(v).getState()));
    }
    return index[v];
  };
  std::vector<unsigned int> targets;
  for (unsigned int v = 0; v < data.numVertices(); ++v) {
    data.getEdges(v, targets);
    for (unsigned int w : targets) {
      const int a = vertex(v), b = vertex(w);
      out.edges.emplace_back(a, b);
    }
  }
  return out;
}

class OmplTreeBuilder final : public RoadmapBuilder {
 public:
  explicit OmplTreeBuilder(MakeTree make) : make_(make) {}
  bool regrows() const override { return true; }
  int regrow(Roadmap& roadmap, const RegrowRequest& request, const StopRequest& stop) override;

 protected:
  RoadmapQuery doBuild(const geometry::ObstacleSet& obstacles,
                       const core::WorkspaceConfig& workspace, const core::RoadmapConfig& cfg,
                       const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                       std::uint32_t seed, Roadmap& out, const StopRequest& stop) override;

 private:
  // Adds the tree's vertices and edges to `out`; the vertices at `from`'s and `to`'s positions
  // are those milestones (added when -1). Returns the links added.
  int merge(const GrownTree& tree, int& from, int& to, const Eigen::Vector3d& from_p,
            const Eigen::Vector3d& to_p, Roadmap& out) const;

  MakeTree make_;
  TreeProblem problem_;  // the build's, for regrowth
  std::uint32_t regrowths_ = 0;
};

int OmplTreeBuilder::merge(const GrownTree& tree, int& from, int& to, const Eigen::Vector3d& from_p,
                           const Eigen::Vector3d& to_p, Roadmap& out) const {
  int links = 0;
  const geometry::ObstacleSet& obstacles = *problem_.obstacles;
  std::vector<int> id(tree.vertices.size(), -1);
  const auto milestone = [&](int v) {
    if (id[v] >= 0) return id[v];
    const Eigen::Vector3d& p = tree.vertices[v];
    int& fixed = p == from_p ? from : p == to_p ? to : id[v];
    if (fixed < 0) fixed = out.addMilestone(p, milestoneClearance(obstacles, problem_.cfg, p));
    return id[v] = fixed;
  };
  for (const auto& [u, v] : tree.edges) {
    const int a = milestone(u), b = milestone(v);
    // A pruned link is never grown again; RRT* may rewire onto an edge it had.
    if (a == b || out.findLink(a, b) >= 0 || out.everRemoved(a, b)) continue;
    out.addLink(
        a, b,
        linkWeight(obstacles, problem_.workspace, problem_.cfg, out.milestone(a), out.milestone(b)),
        true);
    ++links;
  }
  if (from < 0)
    from = out.addMilestone(from_p, milestoneClearance(obstacles, problem_.cfg, from_p));
  if (to < 0) to = out.addMilestone(to_p, milestoneClearance(obstacles, problem_.cfg, to_p));
  return links;
}

RoadmapQuery OmplTreeBuilder::doBuild(const geometry::ObstacleSet& obstacles,
                                      const core::WorkspaceConfig& workspace,
                                      const core::RoadmapConfig& cfg, const Eigen::Vector3d& start,
                                      const Eigen::Vector3d& goal, std::uint32_t seed, Roadmap& out,
                                      const StopRequest& stop) {
  const auto t0 = std::chrono::steady_clock::now();
  problem_ = {&obstacles, workspace, cfg, start, goal, seed, {}};
  regrowths_ = 0;
  const GrownTree tree = growTree(make_, problem_, stop);
  RoadmapQuery q;
  merge(tree, q.start, q.goal, start, goal, out);
  q.connected = out.connected(q.start, q.goal);
  q.stopped = tree.stopped;
  q.budget_exhausted = !q.connected && !tree.stopped && tree.time_up;
  q.start_component = out.componentSize(q.start);
  q.goal_component = out.componentSize(q.goal);
  q.seconds = core::secondsSince(t0);
  return q;
}

// Where a new link may not go: through an obstacle, or within avoid_radius of a place where the
// robot failed, unless it leaves `from` and comes nearest to that place at `from` (it leads away;
// the robot restarts from there, perhaps inside that distance).
bool passesAFailure(const RegrowRequest& r, const Eigen::Vector3d& from, const Eigen::Vector3d& a,
                    const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  for (const Eigen::Vector3d& p : r.failures) {
    const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    if ((a + t * ab - p).norm() >= r.avoid_radius) continue;
    if ((t == 0.0 && a == from) || (t == 1.0 && b == from)) continue;
    return true;
  }
  return false;
}

int OmplTreeBuilder::regrow(Roadmap& roadmap, const RegrowRequest& request,
                            const StopRequest& stop) {
  if (!problem_.obstacles || request.from < 0 || request.goal < 0) return 0;
  TreeProblem p = problem_;
  p.start = roadmap.milestone(request.from).position;
  p.goal = roadmap.milestone(request.goal).position;
  // Seeds apart from the first build's: the build seed's sequence, one further per regrowth.
  p.seed = deriveSeed(problem_.seed, ++regrowths_);
  const geometry::ObstacleSet& obstacles = *problem_.obstacles;
  const Eigen::Vector3d from = p.start;
  // The segments of removed links are not grown again (a tree grows them from their milestones:
  // the link from `from` straight to the goal, say, when the failure lies behind `from`).
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> removed;
  for (const Link& l : roadmap.links())
    if (l.pruned || l.invalid)
      removed.emplace_back(roadmap.milestone(l.a).position, roadmap.milestone(l.b).position);
  p.blocked = [&obstacles, &request, &removed, from](const Eigen::Vector3d& a,
                                                     const Eigen::Vector3d& b) {
    const bool again = std::any_of(removed.begin(), removed.end(), [&](const auto& r) {
      return (r.first == a && r.second == b) || (r.first == b && r.second == a);
    });
    return again || obstacles.segmentCollides(a, b) || passesAFailure(request, from, a, b);
  };
  const GrownTree tree = growTree(make_, p, stop);
  int start = request.from, goal = request.goal;
  return merge(tree, start, goal, p.start, p.goal, roadmap);
}

}  // namespace

// Registered in RoadmapBuilder.cpp.
std::unique_ptr<RoadmapBuilder> makeOmplRrtBuilder() {
  return std::make_unique<OmplTreeBuilder>(&makeRrt);
}
std::unique_ptr<RoadmapBuilder> makeOmplRrtConnectBuilder() {
  return std::make_unique<OmplTreeBuilder>(&makeRrtConnect);
}
std::unique_ptr<RoadmapBuilder> makeOmplRrtStarBuilder() {
  return std::make_unique<OmplTreeBuilder>(&makeRrtStar);
}
std::unique_ptr<RoadmapBuilder> makeOmplBitStarBuilder() {
  return std::make_unique<OmplTreeBuilder>(&makeBitStar);
}

}  // namespace softpath::planning
