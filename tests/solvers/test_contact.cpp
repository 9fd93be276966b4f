// The non-penetration constraint: nodes never end a step inside an obstacle, fast motion does
// not tunnel through thin walls, and sharp obstacle features do not cut between nodes.
#include <gtest/gtest.h>

#include "core/PressureModel.h"
#include "core/SpringNetwork.h"
#include "geometry/ObstacleSet.h"
#include "geometry/Primitives.h"
#include "solvers/ContactResolver.h"
#include "solvers/Integrator.h"
#include "solvers/RobotDynamics.h"

using namespace softpath;

namespace {

struct Scene {
  core::SpringNetwork net;
  core::PressureModel gas;
  solvers::RobotDynamics dyn;
  geometry::ObstacleSet obstacles;
  explicit Scene(const std::vector<core::TriangleMesh>& parts,
                 Eigen::Vector3d center = Eigen::Vector3d::Zero())
      : net(geometry::icosphere(1.0, 2, center), {1.0, 200.0, 0.0}),
        gas(core::PressureModel::autoNRT(4.0, 200.0, net.characteristicRadius(), net.restVolume()),
            net.restVolume()),
        dyn(net, gas, 2.0) {
    for (const auto& p : parts) obstacles.add(p);
    obstacles.finalize(net.longestRestEdge(), 2 * net.longestRestEdge());
  }
};

int nodesInside(const geometry::ObstacleSet& o, const Eigen::VectorXd& X) {
  int n = 0;
  for (int i = 0; i < X.size() / 3; ++i) n += o.isInside(X.segment<3>(3 * i));
  return n;
}

}  // namespace

TEST(ContactResolver, BallThrownOntoAFloorNeverEndsAStepInsideIt) {
  Scene s({geometry::box({-5, -5, -1}, {5, 5, 0})}, {0, 0, 1.05});
  solvers::ContactResolver contact(s.obstacles, s.net, 0.01);
  auto integ = solvers::Integrator::create("implicit_euler");
  Eigen::VectorXd X = s.net.restPositions(), V = Eigen::VectorXd::Zero(X.size());
  Eigen::VectorXd gravity(X.size());
  for (int i = 0; i < s.net.numNodes(); ++i)
    gravity.segment<3>(3 * i) = s.net.masses()[i] * Eigen::Vector3d(0, 0, -30);
  for (int i = 0; i < s.net.numNodes(); ++i) V.segment<3>(3 * i) = Eigen::Vector3d(1, 0, -8);
  int touching = 0;
  for (int step = 0; step < 300; ++step) {
    const Eigen::VectorXd Xp = X;
    ASSERT_TRUE(integ->step(s.dyn, gravity, 0.005, X, V).ok);
    const auto stats = contact.resolve(Xp, X, V);
    touching = std::max(touching, stats.nodes_in_contact);
    ASSERT_EQ(nodesInside(s.obstacles, X), 0) << "step " << step;
    ASSERT_EQ(stats.node_penetration, 0.0);
  }
  EXPECT_GT(touching, 5);  // it did land and spread on the floor
  // At rest on the floor: no node moves into it.
  for (int i = 0; i < s.net.numNodes(); ++i) EXPECT_GE(X[3 * i + 2], -1e-9);
}

TEST(ContactResolver, FastBallDoesNotTunnelThroughAThinWall) {
  // 0.05 thick wall; the ball moves 0.3 per step, six times the thickness.
  Scene s({geometry::box({-3, -3, 1.2}, {3, 3, 1.25})});
  solvers::ContactResolver contact(s.obstacles, s.net, 0.01);
  auto integ = solvers::Integrator::create("implicit_euler");
  Eigen::VectorXd X = s.net.restPositions(), V = Eigen::VectorXd::Zero(X.size());
  for (int i = 0; i < s.net.numNodes(); ++i) V.segment<3>(3 * i) = Eigen::Vector3d(0, 0, 60);
  int entries = 0;
  for (int step = 0; step < 40; ++step) {
    const Eigen::VectorXd Xp = X;
    ASSERT_TRUE(integ->step(s.dyn, Eigen::VectorXd(), 0.005, X, V).ok);
    entries += contact.resolve(Xp, X, V).swept_entries;
    for (int i = 0; i < s.net.numNodes(); ++i)
      ASSERT_LT(X[3 * i + 2], 1.2 + 1e-9) << "node " << i << " step " << step;
  }
  EXPECT_GT(entries, 0);
}

TEST(ContactResolver, SharpEdgeDoesNotCutBetweenNodes) {
  // A thin blade, 0.02 thick, far thinner than the ball's edges (about 0.3), pushed into the
  // ball's side: only the feature test stops it from passing between nodes.
  Scene s({geometry::box({0.8, -2, -0.01}, {3, 2, 0.01})});
  solvers::ContactResolver contact(s.obstacles, s.net, 0.01);
  ASSERT_GT(contact.numFeaturePoints(), 8);
  auto integ = solvers::Integrator::create("implicit_euler");
  Eigen::VectorXd X = s.net.restPositions(), V = Eigen::VectorXd::Zero(X.size());
  // Resolve the initial overlap (the blade already reaches 0.2 into the ball).
  Eigen::VectorXd Xp = X;
  contact.resolve(Xp, X, V);
  Eigen::VectorXd push(X.size());
  for (int i = 0; i < s.net.numNodes(); ++i)
    push.segment<3>(3 * i) = s.net.masses()[i] * Eigen::Vector3d(40, 0, 0);
  int pushes = 0;
  for (int step = 0; step < 100; ++step) {
    Xp = X;
    ASSERT_TRUE(integ->step(s.dyn, push, 0.005, X, V).ok);
    const auto stats = contact.resolve(Xp, X, V);
    pushes += stats.feature_pushes;
    ASSERT_EQ(nodesInside(s.obstacles, X), 0);
    EXPECT_LE(contact.featurePenetration(X), 0.01) << "step " << step;
  }
  EXPECT_GT(pushes, 0);
}

TEST(ContactResolver, NodeBesideTheRimOfAnOpeningSlidesRoundItInsteadOfHooking) {
  // The ball's top node rises into the underside of a wall just beside the rim of the opening
  // (the free side y > rim): on the sharp edge it would only lose its upward velocity and stay
  // hooked under the wall; the rounded edge turns that push into a slide toward the opening.
  // Far from the rim the face is flat and nothing turns.
  Scene probe({});
  int top = 0;
  const Eigen::VectorXd rest = probe.net.restPositions();
  for (int i = 0; i < probe.net.numNodes(); ++i)
    if (rest[3 * i + 2] > rest[3 * top + 2]) top = i;
  const Eigen::Vector3d p = rest.segment<3>(3 * top);
  auto slideAfterHit = [&](double rim_offset) -> Eigen::Vector3d {  // a copy: V is local
    const double underside = p.z() + 0.002;
    Scene s({geometry::box({p.x() - 2, p.y() - 3, underside},
                           {p.x() + 2, p.y() + rim_offset, underside + 0.25})});
    solvers::ContactResolver contact(s.obstacles, s.net, 0.01);
    Eigen::VectorXd X = rest, V = Eigen::VectorXd::Zero(X.size());
    for (int i = 0; i < s.net.numNodes(); ++i) X[3 * i + 2] += 0.01, V[3 * i + 2] = 4.0;
    const auto stats = contact.resolve(rest, X, V);
    EXPECT_GE(stats.swept_entries, 1);
    EXPECT_EQ(nodesInside(s.obstacles, X), 0);
    // Above the underside only in the opening: the slide goes round the rim, not into the wall.
    if (X[3 * top + 2] > underside) {
      EXPECT_GT(X[3 * top + 1], p.y() + rim_offset);
    }
    return V.segment<3>(3 * top);
  };
  const Eigen::Vector3d beside = slideAfterHit(0.001);
  EXPECT_GT(beside.y(), 1.0);  // toward the opening, a good part of the 4 it rose with
  EXPECT_GT(beside.z(), 0.0);  // and up round the rim
  const Eigen::Vector3d far = slideAfterHit(0.5);
  EXPECT_NEAR(far.y(), 0.0, 1e-9);
  EXPECT_NEAR(far.z(), 0.0, 1e-9);
}
