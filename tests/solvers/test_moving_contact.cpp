// Contact with moving obstacles: a plate at constant velocity pushes a resting ball along and no
// node ever ends a step inside the plate at that step's time; the ball ends up moving with the
// plate (the contact removed the inward velocity relative to the plate, not to the world). A
// moving obstacle far from the robot leaves every node's bits as they were.
#include <gtest/gtest.h>

#include "core/PressureModel.h"
#include "core/SpringNetwork.h"
#include "geometry/ObstacleMotion.h"
#include "geometry/Primitives.h"
#include "solvers/ContactResolver.h"
#include "solvers/Integrator.h"
#include "solvers/RobotDynamics.h"

using namespace softpath;

namespace {

struct Ball {
  core::SpringNetwork net{geometry::icosphere(1.0, 2), {1.0, 200.0, 0.0}};
  core::PressureModel gas{
      core::PressureModel::autoNRT(4.0, 200.0, net.characteristicRadius(), net.restVolume()),
      net.restVolume()};
  solvers::RobotDynamics dyn{net, gas, 2.0};
};

geometry::MovingObstacle plate(double x0, const Eigen::Vector3d& velocity, double cell) {
  geometry::MovingObstacle p;
  p.rest.add(geometry::box({x0 - 0.2, -2, -2}, {x0, 2, 2}));
  p.rest.finalize(cell, 2 * cell);
  p.motion = geometry::ObstacleMotion::constantVelocity(velocity, Eigen::Vector3d::Zero(),
                                                        Eigen::Vector3d::Zero());
  return p;
}

}  // namespace

TEST(MovingContact, PlateAtConstantVelocityPushesARestingBallWithoutEnteringIt) {
  Ball b;
  const double speed = 1.0, dt = 0.005;
  const geometry::MovingObstacle p = plate(-1.1, {speed, 0, 0}, b.net.longestRestEdge());
  geometry::ObstacleSet none;
  none.finalize(b.net.longestRestEdge(), 2 * b.net.longestRestEdge());
  solvers::ContactResolver contact(none, b.net, 0.01);
  contact.addMoving(p);
  auto integ = solvers::Integrator::create("implicit_euler");
  Eigen::VectorXd X = b.net.restPositions(), V = Eigen::VectorXd::Zero(X.size());
  int touching = 0;
  const int steps = 400;  // the plate travels 2, the ball's diameter
  for (int step = 1; step <= steps; ++step) {
    const Eigen::VectorXd Xp = X;
    ASSERT_TRUE(integ->step(b.dyn, Eigen::VectorXd(), dt, X, V).ok);
    const double t = step * dt;
    const auto stats = contact.resolve(Xp, X, V, t - dt, t);
    touching = std::max(touching, stats.nodes_in_contact);
    for (int i = 0; i < b.net.numNodes(); ++i)
      ASSERT_FALSE(p.isInside(X.segment<3>(3 * i), t)) << "node " << i << " step " << step;
    ASSERT_EQ(contact.nodePenetration(X, t), 0.0);
  }
  EXPECT_GT(touching, 3);
  // Contact began at t = 0.1 (the gap): the ball was carried about 1.9 and moves with the plate.
  const Eigen::Vector3d c = b.net.centroid(X);
  EXPECT_GT(c.x(), 1.5);
  EXPECT_LT(c.x(), 2.2);
  EXPECT_LT(std::abs(c.y()) + std::abs(c.z()), 0.05);
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (int i = 0; i < b.net.numNodes(); ++i) v += b.net.masses()[i] * V.segment<3>(3 * i);
  v /= b.net.totalMass();
  EXPECT_NEAR(v.x(), speed, 0.1);
  // The plate's face is at x = -1.1 + t: no node behind it.
  for (int i = 0; i < b.net.numNodes(); ++i) EXPECT_GE(X[3 * i], -1.1 + steps * dt - 1e-9);
}

TEST(MovingContact, MovingObstacleFarAwayLeavesTheStepBitForBit) {
  Ball b;
  const double cell = b.net.longestRestEdge();
  geometry::ObstacleSet floor;
  floor.add(geometry::box({-5, -5, -2}, {5, 5, -1.0}));
  floor.finalize(cell, 2 * cell);
  const geometry::MovingObstacle far = plate(-20, {0.5, 0.2, 0}, cell);
  solvers::ContactResolver alone(floor, b.net, 0.01), with(floor, b.net, 0.01);
  with.addMoving(far);
  Eigen::VectorXd X = b.net.restPositions(), V = Eigen::VectorXd::Zero(X.size());
  for (int i = 0; i < b.net.numNodes(); ++i) V.segment<3>(3 * i) = Eigen::Vector3d(0.3, 0, -2);
  const Eigen::VectorXd Xp = X;
  X.array() += 0.01;
  for (int i = 0; i < b.net.numNodes(); ++i) X[3 * i + 2] -= 0.05;  // into the floor
  Eigen::VectorXd X1 = X, V1 = V, X2 = X, V2 = V;
  const auto s1 = alone.resolve(Xp, X1, V1);
  const auto s2 = with.resolve(Xp, X2, V2, 1.0, 1.005);
  EXPECT_GT(s1.swept_entries, 0);  // the floor caught nodes moving into it
  EXPECT_EQ(s1.swept_entries, s2.swept_entries);
  EXPECT_EQ(s1.projections, s2.projections);
  EXPECT_TRUE(X1 == X2);
  EXPECT_TRUE(V1 == V2);
  EXPECT_EQ(alone.contacts().size(), with.contacts().size());
}
