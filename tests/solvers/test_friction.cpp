// The smoothed, lagged Coulomb friction of solvers/Friction.h: the force is minus the gradient of
// its dissipation potential, the Hessian is the gradient's derivative (both against central
// differences) in the sticking, transition and sliding ranges; the secant reproduces the force
// and is positive semi-definite; the force is bounded by mu_s lambda, reaches mu_k lambda when
// sliding and has no normal component. In the implicit step a node pressed on a floor stays
// put under a tangential pull below mu_s lambda and slides under one above it.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "solvers/Friction.h"
#include "solvers/Integrator.h"
#include "support/TestRobots.h"

namespace softpath {
namespace {

solvers::FrictionParams params(double ms, double mk) { return {ms, mk, 0.05}; }

solvers::FrictionContact contact() {
  return {0, Eigen::Vector3d(0.3, -0.2, 1.0).normalized(), 2.5};
}

// A velocity whose slip (part in the contact's tangent plane) has length y, plus a normal part.
Eigen::Vector3d velocityWithSlip(const solvers::FrictionContact& c, double y) {
  const Eigen::Vector3d t = c.normal.cross(Eigen::Vector3d(1, 2, 3)).normalized();
  const Eigen::Vector3d s = c.normal.cross(t);
  return y * (0.8 * t + 0.6 * s) + 0.7 * c.normal;
}

TEST(Friction, GradientAndHessianMatchFiniteDifferencesInEveryRange) {
  const solvers::FrictionContact c = contact();
  for (const auto& [ms, mk] : {std::pair{0.3, 0.3}, std::pair{0.6, 0.4}}) {
    const solvers::FrictionParams p = params(ms, mk);
    // Sticking (below eps), the mu_s -> mu_k transition (eps..2 eps) and sliding (beyond).
    for (double y : {0.004, 0.02, 0.045, 0.06, 0.075, 0.095, 0.3, 2.0}) {
      const Eigen::Vector3d v = velocityWithSlip(c, y);
      const double step = 1e-6;
      Eigen::Vector3d fd_gradient;
      Eigen::Matrix3d fd_hessian;
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d e = step * Eigen::Vector3d::Unit(k);
        fd_gradient[k] =
            (solvers::frictionPotential(p, c, v + e) - solvers::frictionPotential(p, c, v - e)) /
            (2 * step);
        fd_hessian.col(k) =
            (solvers::frictionGradient(p, c, v + e) - solvers::frictionGradient(p, c, v - e)) /
            (2 * step);
      }
      const Eigen::Vector3d g = solvers::frictionGradient(p, c, v);
      EXPECT_LT((g - fd_gradient).norm(), 1e-7 * (1 + g.norm())) << "y " << y << " mu_s " << ms;
      const Eigen::Matrix3d H = solvers::frictionHessian(p, c, v);
      EXPECT_LT((H - fd_hessian).norm(), 1e-5 * (1 + H.norm())) << "y " << y << " mu_s " << ms;
      // The secant gives the same force, and is PSD (its eigenvalues: 0 along the normal, and
      // lambda mu f1 / y twice).
      const Eigen::Matrix3d S = solvers::frictionSecant(p, c, v);
      EXPECT_LT((S * v - g).norm(), 1e-12 * (1 + g.norm()));
      const Eigen::Vector3d eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(S).eigenvalues();
      EXPECT_GT(eig.minCoeff(), -1e-12);
      // Friction acts in the tangent plane only, against the slip, never beyond mu_s lambda.
      EXPECT_NEAR(g.dot(c.normal), 0, 1e-12);
      EXPECT_GT(g.dot(v), 0);
      EXPECT_LE(g.norm(), ms * c.normal_force * (1 + 1e-12));
    }
  }
}

TEST(Friction, ForceIsStaticUpToTheSlipSpeedAndKineticBeyondTwiceIt) {
  const solvers::FrictionContact c = contact();
  const solvers::FrictionParams p = params(0.6, 0.4);
  const auto magnitude = [&](double y) {
    return solvers::frictionGradient(p, c, velocityWithSlip(c, y)).norm();
  };
  EXPECT_NEAR(magnitude(p.slip_speed), 0.6 * c.normal_force, 1e-12);
  EXPECT_NEAR(magnitude(0.5 * p.slip_speed), 0.75 * 0.6 * c.normal_force, 1e-12);  // f1 = 3/4
  EXPECT_NEAR(magnitude(2 * p.slip_speed), 0.4 * c.normal_force, 1e-12);
  EXPECT_NEAR(magnitude(10.0), 0.4 * c.normal_force, 1e-12);
  EXPECT_LT(magnitude(0.0), 1e-12);
  // At rest the Hessian is the secant, 2 mu_s lambda / eps in the tangent plane.
  const Eigen::Matrix3d H = solvers::frictionHessian(p, c, 0.7 * c.normal);
  const Eigen::Matrix3d T = Eigen::Matrix3d::Identity() - c.normal * c.normal.transpose();
  EXPECT_LT((H - 2 * 0.6 * c.normal_force / p.slip_speed * T).norm(), 1e-9);
}

// Two nodes joined by a spring, both resting on z = 0 with normal force lambda = m g and pulled
// along x by F each: the implicit step with the friction's secant holds them below mu_s m g and
// lets them slide at (F - mu_k m g) / m above it.
TEST(Friction, TheImplicitStepHoldsBelowAndSlidesAboveTheStaticLimit) {
  const double m = 0.5, g = 9.81, h = 0.005, ms = 0.6, mk = 0.4;
  const solvers::FrictionParams p{ms, mk, 0.01};
  for (const double pull : {0.9 * ms * m * g, 1.2 * ms * m * g}) {
    test_support::TwoNodeSpring pair(m, 10.0, 1.0);
    pair.dyn.setFriction(
        p, {{0, Eigen::Vector3d::UnitZ(), m * g}, {1, Eigen::Vector3d::UnitZ(), m * g}});
    auto integrator = solvers::Integrator::create("implicit_euler");
    ASSERT_TRUE(integrator->caps().friction);
    Eigen::VectorXd X = pair.net.restPositions(), V = Eigen::VectorXd::Zero(6);
    Eigen::VectorXd external = Eigen::VectorXd::Zero(6);
    external[0] = external[3] = pull;
    const int steps = 200;  // one second
    double v_half = 0;
    for (int s = 1; s <= steps; ++s) {
      ASSERT_TRUE(integrator->step(pair.dyn, external, h, X, V).ok);
      if (s == steps / 2) v_half = V[0];
    }
    const double x = X[0] - pair.net.restPositions()[0];
    if (pull < ms * m * g) {
      EXPECT_LT(std::abs(x), p.slip_speed * 1.0) << "held below the static limit (creep < eps t)";
    } else {
      // Sliding: the acceleration over the second half-second within 1 %. (From rest the secant,
      // lagged by a step, brakes by mu_k g h / k at step k: the speed lags by h mu_k g ln k, 4 %
      // of a t after the first second, 1 % of it over the second half.)
      const double a = (pull - mk * m * g) / m;
      EXPECT_NEAR((V[0] - v_half) / 0.5, a, 0.01 * a);
      EXPECT_GT(x, 0.85 * 0.5 * a);
    }
  }
}

}  // namespace
}  // namespace softpath
