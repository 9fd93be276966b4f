// The membrane model of the robot (robot.material.model: membrane): the network's elastic
// gradient and assembled stiffness against finite differences, the rest shape an equilibrium,
// and the auto modulus (2 k_edge / sqrt(3)) giving the spring network's in-plane stiffness.
#include <gtest/gtest.h>

#include <cmath>

#include "core/PressureModel.h"
#include "core/SpringNetwork.h"
#include "geometry/Primitives.h"
#include "solvers/RobotDynamics.h"

using namespace softpath;

namespace {

constexpr double kEdge = 100.0;

core::SpringNetworkParams membraneParams() {
  core::SpringNetworkParams p;
  p.edge_stiffness = kEdge;
  p.membrane = true;
  p.membrane_lame = core::membraneLame(2 * kEdge / std::sqrt(3.0), 1.0 / 3.0, 1.0);
  return p;
}

double elastic(const core::SpringNetwork& net, const Eigen::VectorXd& X) {
  return net.elasticEnergy(X);
}

Eigen::VectorXd gradient(const core::SpringNetwork& net, const Eigen::VectorXd& X) {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(X.size());
  net.addElasticGradient(X, g);
  return g;
}

}  // namespace

TEST(MembraneNetwork, GradientMatchesFiniteDifferencesOfTheEnergy) {
  const core::SpringNetwork net(geometry::icosphere(1.0, 1), membraneParams());
  Eigen::VectorXd X = net.restPositions();
  srand(3);
  X += 0.05 * Eigen::VectorXd::Random(X.size());
  const Eigen::VectorXd g = gradient(net, X);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd d = Eigen::VectorXd::Random(X.size());
    const double h = 1e-6;
    const double fd = (elastic(net, X + h * d) - elastic(net, X - h * d)) / (2 * h);
    EXPECT_NEAR(g.dot(d), fd, 1e-6 * std::abs(fd) + 1e-9);
  }
}

TEST(MembraneNetwork, StiffnessMatchesTheForceJacobianWhenStretched) {
  const core::SpringNetwork net(geometry::icosphere(1.0, 1), membraneParams());
  const core::PressureModel gas(0.0, net.restVolume());
  const solvers::RobotDynamics dyn(net, gas, 0.0);
  // Stretched by 20 % everywhere: every triangle's Hessian is positive definite, so the
  // SPD projection leaves it exact.
  const Eigen::VectorXd X = 1.2 * net.restPositions();
  solvers::SparseMatrix K;
  dyn.assembleSpringStiffness(X, K);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd d = Eigen::VectorXd::Random(X.size());
    const double h = 1e-6;
    const Eigen::VectorXd fd = (gradient(net, X + h * d) - gradient(net, X - h * d)) / (2 * h);
    EXPECT_LT((K * d - fd).norm(), 1e-5 * fd.norm());
  }
  EXPECT_LT((Eigen::MatrixXd(K) - Eigen::MatrixXd(K).transpose()).norm(), 1e-9 * K.norm());
}

TEST(MembraneNetwork, RestIsAnEquilibriumAndTheEdgeSpringsCarryNothing) {
  const core::SpringNetwork net(geometry::icosphere(1.0, 2), membraneParams());
  EXPECT_LT(gradient(net, net.restPositions()).norm(), 1e-10);
  for (const core::Spring& s : net.springs()) EXPECT_EQ(s.stiffness, 0.0);
  EXPECT_EQ(net.membraneElements().size(), static_cast<std::size_t>(net.faces().rows()));
  // The edges still measure strain for robot.limits.
  EXPECT_NEAR(net.maxEdgeStrain(1.1 * net.restPositions()), 0.1, 1e-12);
}

TEST(MembraneNetwork, AutoModulusGivesTheSpringLatticeInPlaneStiffness) {
  // Inflated by 1 %: the springs store k/2 eps^2 sum L^2, the membrane sqrt(3) k eps^2 A (equal
  // on a lattice of equilateral triangles); the icosphere's triangles are nearly equilateral.
  for (int subdivisions : {1, 2, 3}) {
    const core::TriangleMesh ball = geometry::icosphere(1.0, subdivisions);
    core::SpringNetworkParams plain;
    plain.edge_stiffness = kEdge;
    const core::SpringNetwork springs(ball, plain);
    const core::SpringNetwork membrane(ball, membraneParams());
    const Eigen::VectorXd X = 1.01 * springs.restPositions();
    const double Es = springs.elasticEnergy(X), Em = membrane.elasticEnergy(X);
    EXPECT_NEAR(Em / Es, 1.0, 0.05) << subdivisions << " subdivisions";
  }
}
