// The open rod through the robot's dynamics (core/Rod.h, solvers/RobotDynamics): the assembled
// stiffness against the force's Jacobian, and a cantilever under its own weight, integrated by
// implicit Euler with CHOLMOD (and the other linear solvers) until it comes to rest, against the
// beam formula delta = q L^4 / (8 EI), converging at second order as the segment count grows.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "core/PressureModel.h"
#include "core/Rod.h"
#include "solvers/Integrator.h"
#include "solvers/RobotDynamics.h"

using namespace softpath;

namespace {

core::RodParams rodParams(int segments) {
  core::RodParams p;
  p.segments = segments;
  p.length = 1.0;
  p.mass = 1.0;
  p.material = {.stretch_stiffness = 1e6, .bending_stiffness = 122.6, .radius = 0.01};
  return p;
}

}  // namespace

TEST(RodDynamics, StiffnessMatchesTheForceJacobianOfAGentlyBentRod) {
  const core::RodParams p = rodParams(8);
  const core::SpringNetwork rod = core::makeRod(p);
  const core::PressureModel gas(0.0, 1.0);
  const solvers::RobotDynamics dyn(rod, gas, 0.0);
  // A gentle bend with every segment stretched by 1 %: each spring's transverse term is positive
  // and each hinge's Hessian is near the straight rod's (semi-definite), so the projections
  // change little; compared in the direction of random motions.
  Eigen::VectorXd X = rod.restPositions();
  for (int i = 0; i <= p.segments; ++i) {
    X[3 * i] *= 1.01;
    X[3 * i + 2] = 0.02 * std::sin(3.0 * i / p.segments);
  }
  solvers::SparseMatrix K;
  dyn.assembleSpringStiffness(X, K);
  std::mt19937 rng(5);
  std::normal_distribution<double> n01;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(X.size());
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd d(X.size());
    for (int i = 0; i < d.size(); ++i) d[i] = n01(rng);
    const double h = 1e-6;
    solvers::ForceEvaluation a, b;
    dyn.evaluate(X + h * d, zero, Eigen::VectorXd(), a);
    dyn.evaluate(X - h * d, zero, Eigen::VectorXd(), b);
    const Eigen::VectorXd fd = -(a.force - b.force) / (2 * h);
    const Eigen::VectorXd Kd = K * d;
    EXPECT_LT((Kd - fd).norm(), 1e-3 * fd.norm()) << "trial " << trial;
  }
}

namespace {

// A cantilever of length L clamped at its base, under its own weight q = m g / L, released
// straight and left to settle under damping. The clamp holds nodes 0 and 1 (a rigid support:
// each a trillion times the rod's mass, with no weight of its own), which clamps the beam
// half a segment from the base (w = 0 and w' = 0 there, to second order, as a staggered grid
// does), so the free length is L - h/2 with h = L / segments. Returns the tip's deflection.
double settledTipDeflection(int segments, const std::string& linear_solver, double* drift,
                            double* speed) {
  const core::RodParams p = rodParams(segments);
  Eigen::VectorXd masses = core::rodVoronoiMasses(p);
  const double g = 9.81;
  Eigen::VectorXd weight = Eigen::VectorXd::Zero(3 * (segments + 1));
  for (int i = 2; i <= segments; ++i) weight[3 * i + 2] = -masses[i] * g;
  masses[0] = masses[1] = 1e12 * p.mass;
  const core::SpringNetwork rod(core::rodRestPositions(p), masses, p.material);
  const core::PressureModel gas(0.0, 1.0);
  // Damping near critical for the first bending mode (omega_1 = 3.52 sqrt(EI / (rho L^4))).
  const double omega1 =
      3.516 * std::sqrt(p.material.bending_stiffness / (p.mass / p.length * std::pow(p.length, 4)));
  const solvers::RobotDynamics dyn(rod, gas, 2 * omega1);
  auto integ = solvers::Integrator::create(
      "implicit_euler",
      {.linear_solver = linear_solver, .refactor = core::RefactorPolicy::kWhenNeeded});
  Eigen::VectorXd X = rod.restPositions(), V = Eigen::VectorXd::Zero(X.size());
  const double h = 0.005;
  for (int k = 0; k < 1200; ++k) EXPECT_TRUE(integ->step(dyn, weight, h, X, V).ok);
  *drift = (X.head<6>() - rod.restPositions().head<6>()).norm();
  *speed = V.lpNorm<Eigen::Infinity>();
  return -X[3 * segments + 2];
}

double beamFormula(int segments) {
  const core::RodParams p = rodParams(segments);
  const double q = p.mass * 9.81 / p.length;
  const double free_length = p.length * (1 - 0.5 / segments);
  return q * std::pow(free_length, 4) / (8 * p.material.bending_stiffness);
}

}  // namespace

TEST(RodDynamics, CantileverUnderItsOwnWeightMatchesTheBeamFormula) {
  double previous_error = 1;
  for (int segments : {8, 16, 32, 64}) {
    double drift = 0, speed = 0;
    const double tip = settledTipDeflection(segments, "cholmod", &drift, &speed);
    const double expected = beamFormula(segments);
    const double error = std::abs(tip - expected) / expected;
    EXPECT_LT(error, 0.015) << segments << " segments: tip " << tip << " formula " << expected;
    EXPECT_LT(drift, 1e-6 * expected) << "the clamp held";
    EXPECT_LT(speed, 1e-4 * expected) << "the rod came to rest";
    if (segments > 8) {  // second order: about 4 times smaller for half the segment length
      EXPECT_LT(error, previous_error / 2.5) << segments << " segments";
    }
    previous_error = error;
  }
  // Against the full length as well: the deflection converges to q L^4 / (8 EI) itself.
  double drift = 0, speed = 0;
  const double tip = settledTipDeflection(64, "cholmod", &drift, &speed);
  const core::RodParams p = rodParams(64);
  const double full = p.mass * 9.81 / (8 * p.material.bending_stiffness);
  EXPECT_NEAR(full, 0.01, 1e-4);  // small deflection: a hundredth of the length
  EXPECT_NEAR(tip / full, 1.0, 0.04);
}

TEST(RodDynamics, CantileverIsTheSameWithEveryLinearSolver) {
  double drift = 0, speed = 0;
  const double reference = settledTipDeflection(16, "cholmod", &drift, &speed);
  for (const std::string solver : {"ldlt", "cg"}) {
    const double tip = settledTipDeflection(16, solver, &drift, &speed);
    EXPECT_NEAR(tip, reference, 1e-6 * reference) << solver;
  }
}
