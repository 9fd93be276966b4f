// Path centring: a point-robot path that crosses the cup's rim off-axis and at a slant comes out
// through the middle of the opening, stays collision-free, keeps its ends, and maps every point
// back to the input segment it came from.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <vector>

#include "core/Config.h"
#include "geometry/ObstacleSet.h"
#include "geometry/Primitives.h"
#include "planning/PathCentering.h"

using namespace softpath;

namespace {

// The Ball in Cup cup (experiments/ball_in_cup.yaml): opening radius 0.9 at z = 2.6.
geometry::ObstacleSet ballInCupCup() {
  core::CupObstacleConfig c;
  c.base_center = {0, 0, 0};
  c.outer_radius = 1.45;
  c.rim_radius = 0.9;
  c.cavity_radius = 1.3;
  c.height = 2.6;
  c.wall = 0.15;
  c.segments = 42;
  geometry::ObstacleSet obstacles;
  obstacles.add(geometry::cup(c));
  obstacles.finalize(0.3, 1.0);
  return obstacles;
}

void expectFree(const geometry::ObstacleSet& obstacles, const std::vector<Eigen::Vector3d>& p) {
  for (std::size_t j = 0; j < p.size(); ++j) {
    EXPECT_FALSE(obstacles.isInside(p[j])) << "point " << j;
    if (j + 1 < p.size()) {
      EXPECT_FALSE(obstacles.segmentCollides(p[j], p[j + 1])) << "segment " << j;
    }
  }
}

// The path's radial distance from the cup axis where it crosses the rim plane (z = 2.6).
double radiusAtRim(const std::vector<Eigen::Vector3d>& p) {
  for (std::size_t j = 0; j + 1 < p.size(); ++j) {
    if ((p[j].z() - 2.6) * (p[j + 1].z() - 2.6) > 0) continue;
    const double t = (2.6 - p[j].z()) / (p[j + 1].z() - p[j].z());
    const Eigen::Vector3d q = p[j] + t * (p[j + 1] - p[j]);
    return std::hypot(q.x(), q.y());
  }
  ADD_FAILURE() << "the path does not cross the rim plane";
  return NAN;
}

}  // namespace

TEST(PathCentering, ASlantedEntryComesThroughTheMiddleOfTheRim) {
  const geometry::ObstacleSet obstacles = ballInCupCup();
  // From above and beside the cup, through the opening 0.7 off its axis, to the goal inside.
  const std::vector<Eigen::Vector3d> path = {{2.5, 0.5, 5.5}, {0.65, 0.3, 3.0}, {0.3, 0, 1.2}};
  expectFree(obstacles, path);
  ASSERT_GT(radiusAtRim(path), 0.6);

  planning::CenteringParams params;
  params.spacing = 0.5;
  params.influence = 3.0;
  const planning::CenteredPath c = planning::centerPath(path, obstacles, params);
  ASSERT_GE(c.points.size(), 8u);
  EXPECT_EQ(c.points.front(), path.front());
  EXPECT_EQ(c.points.back(), path.back());
  expectFree(obstacles, c.points);
  EXPECT_LT(radiusAtRim(c.points), 0.25);
  EXPECT_GT(c.iterations, 1);

  // Every point names the input segment it came from, in order.
  ASSERT_EQ(c.segment.size(), c.points.size());
  EXPECT_EQ(c.segment.front(), 0);
  EXPECT_EQ(c.segment.back(), 1);
  for (std::size_t j = 1; j < c.segment.size(); ++j) EXPECT_LE(c.segment[j - 1], c.segment[j]);
}

TEST(PathCentering, WithoutObstaclesThePathIsOnlyResampled) {
  geometry::ObstacleSet none;
  none.finalize(0.3, 1.0);
  const std::vector<Eigen::Vector3d> path = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}};
  planning::CenteringParams params;
  params.spacing = 0.5;
  const planning::CenteredPath c = planning::centerPath(path, none, params);
  ASSERT_EQ(c.points.size(), 7u);  // 4 pieces of 0.5 and 2 of 0.5, and the start
  EXPECT_TRUE(c.points[4].isApprox(Eigen::Vector3d(2, 0, 0)));
  EXPECT_EQ(c.segment, (std::vector<int>{0, 0, 0, 0, 0, 1, 1}));
}

TEST(PathCentering, APathGrazingAnObstacleMovesAwayFromIt) {
  // A path that grazes a box 0.05 above its top face is pushed off it.
  core::TriangleMesh box = geometry::box(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 1, 1));
  geometry::ObstacleSet obstacles;
  obstacles.add(box);
  obstacles.finalize(0.3, 1.0);
  const std::vector<Eigen::Vector3d> path = {{-3, 0, 1.05}, {3, 0, 1.05}};
  planning::CenteringParams params;
  params.spacing = 0.25;
  params.influence = 0.8;
  const planning::CenteredPath c = planning::centerPath(path, obstacles, params);
  expectFree(obstacles, c.points);
  const Eigen::Vector3d mid = c.points[c.points.size() / 2];
  EXPECT_GT(obstacles.clearance(mid), 0.3);
  EXPECT_NEAR(mid.y(), 0, 1e-9);  // the push is along the obstacle's normal only
}

namespace {
// A plate `thickness` thick across x = x0, wide enough that no test segment passes round it.
geometry::ObstacleSet plateAcrossX(double x0, double thickness) {
  geometry::ObstacleSet obstacles;
  obstacles.add(geometry::box(Eigen::Vector3d(x0 - 0.5 * thickness, -2, -2),
                              Eigen::Vector3d(x0 + 0.5 * thickness, 2, 2)));
  obstacles.finalize(0.3, 1.0);
  return obstacles;
}
}  // namespace

TEST(PathCentering, ASegmentThroughAThinWallIsNotFree) {
  // Clearances 0.69 and 0.29: the larger is above half the length, but the two free balls
  // leave the stretch 0.69 < x < 0.71 uncovered, where the wall is.
  const geometry::ObstacleSet wall = plateAcrossX(0.7, 0.02);
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0);
  const double da = wall.clearance(a), db = wall.clearance(b);
  ASSERT_NEAR(da, 0.69, 1e-9);
  ASSERT_NEAR(db, 0.29, 1e-9);
  EXPECT_FALSE(planning::segmentFree(wall, a, da, b, db));
  // Balls that do cover the segment need no exact test, and are right.
  const geometry::ObstacleSet far_wall = plateAcrossX(1.5, 0.02);
  EXPECT_TRUE(planning::segmentFree(far_wall, a, far_wall.clearance(a), b, far_wall.clearance(b)));
}

TEST(PathCentering, CentredPathsRoundAThinPlateKeepEverySegmentFree) {
  // Random paths from one side of a thin plate to the other, round its edge; a small influence
  // lets the band move points close to the plate, where a loose free-segment bound lets a
  // segment through it.
  geometry::ObstacleSet plate;
  plate.add(geometry::box(Eigen::Vector3d(-2, -2, -0.01), Eigen::Vector3d(2, 2, 0.01)));
  plate.finalize(0.3, 1.0);
  planning::CenteringParams params;
  params.spacing = 0.5;
  params.influence = 0.3;
  std::srand(7);
  auto uniform = [](double lo, double hi) {
    return lo + (hi - lo) * (std::rand() / (RAND_MAX + 1.0));
  };
  int colliding = 0, paths = 0;
  for (int n = 0; n < 1200; ++n) {
    const double y = uniform(-1.8, 1.8), x = 2.0 + uniform(0.05, 0.4);
    const std::vector<Eigen::Vector3d> path = {
        {uniform(-1.8, 1.8), uniform(-1.8, 1.8), uniform(0.02, 0.6)},
        {x, y, uniform(0.02, 0.3)},
        {x, y, -uniform(0.02, 0.3)},
        {uniform(-1.8, 1.8), uniform(-1.8, 1.8), -uniform(0.02, 0.6)}};
    if (plate.segmentCollides(path[0], path[1]) || plate.segmentCollides(path[2], path[3]))
      continue;
    ++paths;
    const planning::CenteredPath c = planning::centerPath(path, plate, params);
    for (std::size_t j = 0; j + 1 < c.points.size(); ++j)
      if (plate.segmentCollides(c.points[j], c.points[j + 1])) {
        ++colliding;
        break;
      }
  }
  ASSERT_GT(paths, 1000);
  EXPECT_EQ(colliding, 0) << "of " << paths << " centred paths";
}
