// Roadmap graph queries and the OMPL roadmap builders. Obstacles are unions of axis-aligned
// boxes, so that links and milestones can be checked independently of ObstacleSet: links by a
// brute-force segment-triangle test against the box meshes, milestones analytically.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/Error.h"
#include "core/TriangleMesh.h"
#include "geometry/ObstacleSet.h"
#include "planning/Roadmap.h"
#include "planning/RoadmapBuilder.h"
#include "support/BoxScenes.h"

namespace softpath::planning {
namespace {

using Eigen::Vector3d;

struct Box {
  Vector3d min, max;
};

// 8 corners (bit k of the index picks max on axis k), 12 triangles, counter-clockwise seen from
// outside; `inward` reverses them (the wall of a cavity).
core::TriangleMesh boxMesh(const Box& b, bool inward = false) {
  core::TriangleMesh m;
  m.V.resize(8, 3);
  for (int i = 0; i < 8; ++i)
    for (int k = 0; k < 3; ++k) m.V(i, k) = (i >> k & 1) ? b.max[k] : b.min[k];
  m.F.resize(12, 3);
  int f = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      const int base = side << axis;
      int q[4] = {base, base | 1 << u, base | 1 << u | 1 << v, base | 1 << v};
      const Vector3d n = (m.vertex(q[1]) - m.vertex(q[0])).cross(m.vertex(q[2]) - m.vertex(q[0]));
      if ((n[axis] > 0) != (side == 1)) std::swap(q[1], q[3]);
      if (inward) std::swap(q[1], q[3]);
      m.F.row(f++) << q[0], q[1], q[2];
      m.F.row(f++) << q[0], q[2], q[3];
    }
  }
  return m;
}

// Closed segment a-b against triangle v0 v1 v2 (Moller-Trumbore). The tolerance makes it
// report grazing contacts too, so it can only be stricter than an exact test.
bool segmentHitsTriangle(const Vector3d& a, const Vector3d& b, const Vector3d& v0,
                         const Vector3d& v1, const Vector3d& v2) {
  constexpr double eps = 1e-9;
  const Vector3d d = b - a, e1 = v1 - v0, e2 = v2 - v0;
  const Vector3d h = d.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) < 1e-14) return false;  // parallel: measure zero for random links
  const Vector3d s = a - v0;
  const double u = s.dot(h) / det;
  if (u < -eps || u > 1 + eps) return false;
  const Vector3d q = s.cross(e1);
  const double v = d.dot(q) / det;
  if (v < -eps || u + v > 1 + eps) return false;
  const double t = e2.dot(q) / det;
  return t >= -eps && t <= 1 + eps;
}

struct Scene {
  std::vector<Box> boxes;  // solid parts
  std::vector<core::TriangleMesh> meshes;
  geometry::ObstacleSet obstacles;
  core::WorkspaceConfig workspace;
  Vector3d start, goal;

  void finalize(double margin = 1.0) {
    for (const auto& m : meshes) obstacles.add(m);
    obstacles.finalize(0.5, margin);
  }
  bool segmentHitsAnyTriangle(const Vector3d& a, const Vector3d& b) const {
    for (const auto& m : meshes)
      for (int f = 0; f < m.numFaces(); ++f)
        if (segmentHitsTriangle(a, b, m.vertex(m.F(f, 0)), m.vertex(m.F(f, 1)),
                                m.vertex(m.F(f, 2))))
          return true;
    return false;
  }
  bool insideSolid(const Vector3d& p) const {
    for (const Box& b : boxes)
      if ((p.array() > b.min.array()).all() && (p.array() < b.max.array()).all()) return true;
    return false;
  }
  double distanceToSolids(const Vector3d& p) const {
    double d = std::numeric_limits<double>::infinity();
    for (const Box& b : boxes) d = std::min(d, (p - p.cwiseMax(b.min).cwiseMin(b.max)).norm());
    return d;
  }
};

void addBox(Scene& s, const Box& b) {
  s.boxes.push_back(b);
  s.meshes.push_back(boxMesh(b));
}

// A wall across x in [4.5, 5.5] with a 2 x 2 hole at y, z in [4, 6]; start and goal on either
// side, their straight segment blocked by the wall.
Scene wallWithHole() {
  Scene s;
  s.workspace.min = Vector3d::Zero();
  s.workspace.max = Vector3d::Constant(10);
  addBox(s, {{4.5, -1, -1}, {5.5, 11, 4}});
  addBox(s, {{4.5, -1, 6}, {5.5, 11, 11}});
  addBox(s, {{4.5, -1, 4}, {5.5, 4, 6}});
  addBox(s, {{4.5, 6, 4}, {5.5, 11, 6}});
  s.start = {1.5, 2, 2};
  s.goal = {8.5, 2, 8};
  s.finalize();
  return s;
}

// Goal sealed in the cavity of a hollow box: outer [3, 7]^3 outward, inner [4, 6]^3 reversed.
Scene sealedGoal() {
  Scene s;
  s.workspace.min = Vector3d::Zero();
  s.workspace.max = Vector3d::Constant(10);
  const Box outer{Vector3d::Constant(3), Vector3d::Constant(7)};
  const Box inner{Vector3d::Constant(4), Vector3d::Constant(6)};
  s.meshes.push_back(boxMesh(outer));
  s.meshes.push_back(boxMesh(inner, true));
  s.start = {1, 1, 1};
  s.goal = {5, 5, 5};
  s.finalize();
  return s;
}

// A square pillar in the middle; the straight start-goal segment runs through it.
Scene pillar() {
  Scene s;
  s.workspace.min = Vector3d::Zero();
  s.workspace.max = Vector3d::Constant(10);
  addBox(s, {{4, 4, -1}, {6, 6, 11}});
  s.start = {1, 5, 5};
  s.goal = {9, 5, 5};
  s.finalize(3.0);
  return s;
}

core::RoadmapConfig roadmapConfig(const std::string& planner, int milestones = 400) {
  core::RoadmapConfig c;
  c.planner = planner;
  c.milestones = milestones;
  c.neighbors = 10;
  c.max_milestones = 4 * milestones;
  return c;
}

RoadmapQuery build(const Scene& s, const core::RoadmapConfig& cfg, std::uint32_t seed,
                   Roadmap& out) {
  return RoadmapBuilder::create(cfg.planner)
      ->build(s.obstacles, s.workspace, cfg, s.start, s.goal, seed, out);
}

double pathWeight(const Roadmap& r, const std::vector<int>& path) {
  double w = 0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const int id = r.findLink(path[i], path[i + 1]);
    EXPECT_GE(id, 0) << "no usable link " << path[i] << "-" << path[i + 1];
    if (id >= 0) w += r.link(id).weight;
  }
  return w;
}

// --- Roadmap graph ---------------------------------------------------------------------------

// Cheapest simple path from `at` to `to` by exhaustive search; infinity if there is none.
double bruteForceCost(const std::vector<std::vector<double>>& w, int at, int to,
                      std::vector<char>& seen) {
  if (at == to) return 0;
  seen[at] = 1;
  double best = std::numeric_limits<double>::infinity();
  for (int v = 0; v < static_cast<int>(w.size()); ++v)
    if (!seen[v] && std::isfinite(w[at][v]))
      best = std::min(best, w[at][v] + bruteForceCost(w, v, to, seen));
  seen[at] = 0;
  return best;
}

TEST(Roadmap, ShortestPathMatchesBruteForceOnRandomGraphs) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> unit(0, 1);
  int connected = 0, disconnected = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 8;
    Roadmap r;
    for (int i = 0; i < n; ++i) r.addMilestone({unit(rng), unit(rng), unit(rng)});
    std::vector<std::vector<double>> w(n, std::vector<double>(n, INFINITY));
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b)
        if (unit(rng) < 0.3) {
          w[a][b] = w[b][a] = 0.1 + unit(rng);
          r.addLink(a, b, w[a][b]);
        }
    std::vector<char> seen(n);
    const double expected = bruteForceCost(w, 0, n - 1, seen);
    const std::vector<int> path = r.shortestPath(0, n - 1);
    if (!std::isfinite(expected)) {
      EXPECT_TRUE(path.empty()) << "trial " << trial;
      EXPECT_FALSE(r.connected(0, n - 1));
      ++disconnected;
      continue;
    }
    ++connected;
    ASSERT_GE(path.size(), 2u) << "trial " << trial;
    EXPECT_EQ(path.front(), 0);
    EXPECT_EQ(path.back(), n - 1);
    EXPECT_TRUE(r.connected(0, n - 1));
    EXPECT_NEAR(pathWeight(r, path), expected, 1e-12) << "trial " << trial;
  }
  // Both outcomes must have been exercised for the comparison to mean anything.
  EXPECT_GT(connected, 10);
  EXPECT_GT(disconnected, 3);
}

// 0 - 1 - 3 is the short way, 0 - 2 - 3 the detour.
Roadmap square() {
  Roadmap r;
  r.addMilestone({0, 0, 0});
  r.addMilestone({1, 0, 0});
  r.addMilestone({0, 1, 0});
  r.addMilestone({1, 1, 0});
  r.addLink(0, 1, 1.0);
  r.addLink(1, 3, 1.0);
  r.addLink(0, 2, 1.5);
  r.addLink(2, 3, 1.5);
  return r;
}

TEST(Roadmap, PruneTakesTheDetourThenLeavesNoPath) {
  Roadmap r = square();
  EXPECT_EQ(r.shortestPath(0, 3), (std::vector<int>{0, 1, 3}));
  EXPECT_TRUE(r.prune(3, 1));  // either direction
  EXPECT_EQ(r.findLink(1, 3), -1);
  EXPECT_FALSE(r.prune(1, 3));  // already pruned
  EXPECT_EQ(r.numPruned(), 1);
  EXPECT_EQ(r.shortestPath(0, 3), (std::vector<int>{0, 2, 3}));
  EXPECT_TRUE(r.prune(0, 2));
  EXPECT_TRUE(r.shortestPath(0, 3).empty());
  EXPECT_FALSE(r.connected(0, 3));
  EXPECT_EQ(r.numPruned(), 2);
  EXPECT_FALSE(r.prune(0, 3));  // never linked
  EXPECT_EQ(r.shortestPath(2, 2), (std::vector<int>{2}));
}

TEST(Roadmap, EqualCostPathsBreakTiesTheSameWay) {
  // Two paths of equal cost: the answer must not change between calls or between copies.
  Roadmap r;
  for (int i = 0; i < 4; ++i) r.addMilestone(Vector3d(i, 0, 0));
  r.addLink(0, 2, 1.0);
  r.addLink(2, 3, 1.0);
  r.addLink(0, 1, 1.0);
  r.addLink(1, 3, 1.0);
  const std::vector<int> first = r.shortestPath(0, 3);
  ASSERT_EQ(first.size(), 3u);
  Roadmap copy = r;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(r.shortestPath(0, 3), first);
  EXPECT_EQ(copy.shortestPath(0, 3), first);
}

TEST(Roadmap, LazyValidationMarksInvalidLinksAndFindsTheValidPath) {
  Roadmap r;
  for (int i = 0; i < 5; ++i) r.addMilestone(Vector3d(i, 0, 0));
  r.addLink(0, 1, 1.0, false);  // shortest way 0-1-2, unchecked
  const int bad = r.addLink(1, 2, 1.0, false);
  r.addLink(0, 3, 1.5, false);  // next 0-3-2, unchecked
  r.addLink(3, 2, 1.5, false);
  r.addLink(0, 4, 5.0, true);  // known-good fallback 0-4-2
  r.addLink(4, 2, 5.0, true);

  std::vector<std::pair<int, int>> asked;
  const auto validate = [&](int a, int b) {
    asked.emplace_back(a, b);
    return !(std::min(a, b) == 1 && std::max(a, b) == 2);
  };
  EXPECT_EQ(r.shortestPath(0, 2, validate), (std::vector<int>{0, 3, 2}));
  EXPECT_EQ(asked, (std::vector<std::pair<int, int>>{{0, 1}, {1, 2}, {0, 3}, {3, 2}}));
  EXPECT_TRUE(r.link(bad).invalid);
  EXPECT_EQ(r.findLink(1, 2), -1);
  EXPECT_TRUE(r.link(r.findLink(0, 1)).checked);  // accepted before the rejection
  EXPECT_TRUE(r.link(r.findLink(0, 3)).checked);

  asked.clear();  // everything on the path is checked now: nothing more to ask
  EXPECT_EQ(r.shortestPath(0, 2, validate), (std::vector<int>{0, 3, 2}));
  EXPECT_TRUE(asked.empty());

  // Rejecting every unchecked link leaves the checked fallback.
  Roadmap s = r;
  s.prune(0, 3);
  EXPECT_EQ(s.shortestPath(0, 2, [](int, int) { return false; }), (std::vector<int>{0, 4, 2}));
}

TEST(Roadmap, AddLinkRejectsBadIds) {
  Roadmap r;
  r.addMilestone(Vector3d::Zero());
  r.addMilestone(Vector3d::Ones());
  EXPECT_THROW(r.addLink(0, 0, 1), std::invalid_argument);
  EXPECT_THROW(r.addLink(0, 2, 1), std::invalid_argument);
  EXPECT_EQ(r.link(r.addLink(0, 1, 2.0)).length, std::sqrt(3.0));
}

// --- Builders --------------------------------------------------------------------------------

TEST(RoadmapBuilder, FactoryKnowsThePlannersAndRejectsOthers) {
  for (const std::string n : {"prm", "prm_star", "lazy_prm"})
    EXPECT_EQ(RoadmapBuilder::create(n)->lazy(), n == "lazy_prm");
  try {
    RoadmapBuilder::create("x");
    FAIL() << "no exception";
  } catch (const core::InputError& e) {
    EXPECT_STREQ(e.what(),
                 "roadmap.planner: unknown planner 'x' (known: prm, prm_star, lazy_prm, rrt, "
                 "rrt_connect, rrt_star, bit_star)");
  }
}

std::string buildError(const Scene& s, const core::RoadmapConfig& cfg, const Vector3d& start,
                       const Vector3d& goal) {
  Roadmap r;
  try {
    RoadmapBuilder::create(cfg.planner)->build(s.obstacles, s.workspace, cfg, start, goal, 1, r);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RoadmapBuilder, RejectsBadInputs) {
  const Scene s = wallWithHole();
  const auto cfg = roadmapConfig("prm", 20);
  EXPECT_NE(buildError(s, cfg, {-1, 5, 5}, s.goal).find("robot.start"), std::string::npos);
  EXPECT_NE(buildError(s, cfg, {-1, 5, 5}, s.goal).find("outside the workspace"),
            std::string::npos);
  const std::string inside = buildError(s, cfg, s.start, {5, 1, 1});
  EXPECT_NE(inside.find("robot.goal"), std::string::npos);
  EXPECT_NE(inside.find("inside an obstacle"), std::string::npos);
  auto bad = cfg;
  bad.milestones = 0;
  EXPECT_NE(buildError(s, bad, s.start, s.goal).find("roadmap.milestones"), std::string::npos);
  bad = cfg;
  bad.neighbors = 0;
  EXPECT_NE(buildError(s, bad, s.start, s.goal).find("roadmap.neighbors"), std::string::npos);
  EXPECT_EQ(buildError(s, cfg, s.start, s.goal), "");
}

class EveryPlanner : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryPlanner, MilestonesAreFreeAndCheckedLinksMissTheObstacles) {
  const Scene s = wallWithHole();
  Roadmap r;
  const RoadmapQuery q = build(s, roadmapConfig(GetParam()), 3, r);
  const bool lazy = GetParam() == "lazy_prm";
  EXPECT_GE(r.numMilestones(), 400);
  EXPECT_GT(r.numLinks(), 400);
  EXPECT_EQ(q.start, r.numMilestones() - 2);
  EXPECT_EQ(q.goal, r.numMilestones() - 1);
  EXPECT_EQ(r.milestone(q.start).position, s.start);
  EXPECT_EQ(r.milestone(q.goal).position, s.goal);
  for (const Milestone& m : r.milestones()) {
    EXPECT_FALSE(s.insideSolid(m.position)) << m.position.transpose();
    EXPECT_TRUE((m.position.array() >= 0).all() && (m.position.array() <= 10).all());
  }
  int crossing = 0;
  for (const Link& l : r.links()) {
    const bool hits =
        s.segmentHitsAnyTriangle(r.milestone(l.a).position, r.milestone(l.b).position);
    const bool query = l.a >= q.start || l.b >= q.start;
    EXPECT_EQ(l.checked, !lazy || query);
    if (l.checked) {
      EXPECT_FALSE(hits) << "link " << l.a << "-" << l.b;
    }
    crossing += hits;
  }
  if (lazy) {
    EXPECT_GT(crossing, 0);  // otherwise the lazy tests would prove nothing
  }
}

TEST_P(EveryPlanner, ConnectsStartAndGoalThroughTheHole) {
  const Scene s = wallWithHole();
  Roadmap r;
  const RoadmapQuery q = build(s, roadmapConfig(GetParam()), 5, r);
  ASSERT_TRUE(q.connected);
  const auto validate = [&](int a, int b) {
    return !s.obstacles.segmentCollides(r.milestone(a).position, r.milestone(b).position);
  };
  const std::vector<int> path = r.shortestPath(q.start, q.goal, validate);
  ASSERT_GE(path.size(), 3u);
  EXPECT_EQ(path.front(), q.start);
  EXPECT_EQ(path.back(), q.goal);
  int through_hole = 0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Vector3d a = r.milestone(path[i]).position, b = r.milestone(path[i + 1]).position;
    EXPECT_FALSE(s.segmentHitsAnyTriangle(a, b));
    EXPECT_TRUE(r.link(r.findLink(path[i], path[i + 1])).checked);
    if ((a.x() - 5) * (b.x() - 5) < 0) {
      const Vector3d c = a + (5 - a.x()) / (b.x() - a.x()) * (b - a);
      EXPECT_TRUE(c.y() > 4 && c.y() < 6 && c.z() > 4 && c.z() < 6) << c.transpose();
      ++through_hole;
    }
  }
  EXPECT_EQ(through_hole % 2, 1);
  if (GetParam() == "lazy_prm") {
    int invalid = 0;
    for (const Link& l : r.links()) invalid += l.invalid;
    EXPECT_GT(invalid, 0);  // the straight way across the wall was tried and rejected
  }
}

using test_support::sameRoadmap;

TEST_P(EveryPlanner, SameSeedSameRoadmapOtherSeedOtherRoadmap) {
  const Scene s = wallWithHole();
  const auto cfg = roadmapConfig(GetParam(), 150);
  Roadmap a, b, c;
  build(s, cfg, 11, a);
  build(s, cfg, 12, b);  // a build in between must not disturb the next one
  build(s, cfg, 11, c);
  EXPECT_TRUE(sameRoadmap(a, c));
  EXPECT_FALSE(sameRoadmap(a, b));
  int moved = 0;
  for (int i = 0; i < std::min(a.numMilestones(), b.numMilestones()) - 2; ++i)
    moved += a.milestone(i).position != b.milestone(i).position;
  EXPECT_GT(moved, 100);
}

TEST_P(EveryPlanner, SealedGoalStaysDisconnectedAfterGrowth) {
  const Scene s = sealedGoal();
  auto cfg = roadmapConfig(GetParam(), 100);
  cfg.max_milestones = 300;
  Roadmap r;
  const RoadmapQuery q = build(s, cfg, 2, r);
  for (const Link& l : r.links()) {
    if (l.checked) {
      EXPECT_FALSE(s.segmentHitsAnyTriangle(r.milestone(l.a).position, r.milestone(l.b).position));
    }
  }
  if (GetParam() == "lazy_prm") {
    // Lazy connectivity counts unchecked links (through the shell, to milestones sampled in the
    // cavity), so only the validated query must fail.
    EXPECT_EQ(q.connected, r.connected(q.start, q.goal));
    const auto validate = [&](int a, int b) {
      return !s.obstacles.segmentCollides(r.milestone(a).position, r.milestone(b).position);
    };
    EXPECT_TRUE(r.shortestPath(q.start, q.goal, validate).empty());
    return;
  }
  EXPECT_FALSE(q.connected);
  EXPECT_FALSE(r.connected(q.start, q.goal));
  EXPECT_TRUE(r.shortestPath(q.start, q.goal).empty());
  EXPECT_EQ(r.numMilestones(), 302);  // grown to the cap, plus start and goal
}

INSTANTIATE_TEST_SUITE_P(Planners, EveryPlanner, ::testing::Values("prm", "prm_star", "lazy_prm"));

TEST(RoadmapBuilder, ClearanceWeightKeepsThePathAwayFromTheObstacle) {
  const Scene s = pillar();
  // Smallest distance to the pillar along the path, sampled finely (analytic box distance).
  const auto pathClearance = [&](const Roadmap& r, const std::vector<int>& path) {
    double c = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i + 1 < path.size(); ++i)
      for (int k = 0; k <= 50; ++k) {
        const Vector3d a = r.milestone(path[i]).position, b = r.milestone(path[i + 1]).position;
        c = std::min(c, s.distanceToSolids(a + k / 50.0 * (b - a)));
      }
    return c;
  };
  auto cfg = roadmapConfig("prm", 300);
  Roadmap plain, weighted;
  const RoadmapQuery qp = build(s, cfg, 9, plain);
  cfg.clearance_weight = 5;
  const RoadmapQuery qw = build(s, cfg, 9, weighted);
  const std::vector<int> pp = plain.shortestPath(qp.start, qp.goal);
  const std::vector<int> pw = weighted.shortestPath(qw.start, qw.goal);
  ASSERT_FALSE(pp.empty());
  ASSERT_FALSE(pw.empty());
  const double cp = pathClearance(plain, pp), cw = pathClearance(weighted, pw);
  EXPECT_GT(cw, cp + 0.2) << "plain " << cp << " weighted " << cw;
  // Weighted links cost more than their length; milestone clearances are filled in.
  for (const Link& l : weighted.links()) EXPECT_GT(l.weight, l.length);
  for (const Link& l : plain.links()) EXPECT_EQ(l.weight, l.length);
  for (const Milestone& m : weighted.milestones())
    EXPECT_NEAR(m.clearance, s.distanceToSolids(m.position), 1e-6);
}

// Pruning round a failure: links through a ball about the failure point go, the origin's links
// that lead away from it stay, and unprune gives the others back.
TEST(Roadmap, PruneNearTakesTheLinksThroughAPlaceAndUnpruneGivesThemBack) {
  Roadmap g;
  const int o = g.addMilestone({0, 0, 0});       // the origin, 0.5 before the failure point
  const int f = g.addMilestone({1, 0, 0});       // beyond the failure point
  const int s = g.addMilestone({0.5, 1, -0.1});  // a link from it to b passes the point
  const int b = g.addMilestone({0.5, -1, 0.1});
  const int back = g.addMilestone({-2, 0, 0});  // behind the origin
  const int far = g.addMilestone({3, 3, 0});
  g.addLink(o, f, 1);
  g.addLink(s, b, 2);
  g.addLink(o, back, 2);
  g.addLink(f, far, 3);
  const auto pruned = g.pruneNear({0.5, 0, 0}, 0.3, o);
  EXPECT_EQ(pruned, (std::vector<std::pair<int, int>>{{o, f}, {s, b}}));
  EXPECT_EQ(g.findLink(o, f), -1);
  EXPECT_EQ(g.findLink(s, b), -1);
  EXPECT_NE(g.findLink(o, back), -1) << "leads away from the failure";
  EXPECT_NE(g.findLink(f, far), -1) << "passes 0.5 from it";
  g.unprune(pruned);
  EXPECT_NE(g.findLink(o, f), -1);
  EXPECT_NE(g.findLink(s, b), -1);
  EXPECT_EQ(g.numPruned(), 0);
}

}  // namespace
}  // namespace softpath::planning
