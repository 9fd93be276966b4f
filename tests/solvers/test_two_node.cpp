// The integrators against the analytic solution of an undamped two-node spring: two masses m, one
// spring k, no gas, no gravity, released at rest with the spring stretched. The separation
// oscillates as L0 + a cos(omega t), omega = sqrt(2 k / m), and the centre of mass stays put.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "solvers/Integrator.h"
#include "support/TestRobots.h"

using namespace softpath;

namespace {

using test_support::TwoNodeSpring;

constexpr double kAmplitude = 0.1;  // of a rest length 1

// Largest position error against the exact solution over the steps of h up to time T.
double worstError(TwoNodeSpring& s, const std::string& integrator,
                  const solvers::IntegratorOptions& options, double h, double T) {
  auto integ = solvers::Integrator::create(integrator, options);
  Eigen::VectorXd X = s.exact(kAmplitude, 0), V = Eigen::VectorXd::Zero(6);
  const int steps = static_cast<int>(std::lround(T / h));
  double worst = 0;
  for (int k = 1; k <= steps; ++k) {
    EXPECT_TRUE(integ->step(s.dyn, Eigen::VectorXd(), h, X, V).ok) << integrator;
    worst = std::max(worst, (X - s.exact(kAmplitude, k * h)).lpNorm<Eigen::Infinity>());
  }
  return worst;
}

}  // namespace

TEST(TwoNodeSpring, IsTheHarmonicOscillatorItClaimsToBe) {
  TwoNodeSpring s(1.0, 50.0, 1.0);
  EXPECT_EQ(s.net.numNodes(), 2);
  EXPECT_EQ(s.net.springs().size(), 1u);
  EXPECT_EQ(s.net.faces().rows(), 0);
  // The force at the exact state is m times the exact acceleration.
  const double t = 0.37;
  const Eigen::VectorXd X = s.exact(kAmplitude, t);
  solvers::ForceEvaluation e;
  s.dyn.evaluate(X, Eigen::VectorXd::Zero(6), Eigen::VectorXd(), e);
  const double w = s.omega();
  const double sep_acc = -kAmplitude * w * w * std::cos(w * t);  // d2/dt2 of the separation
  EXPECT_NEAR(e.force[3] / s.m, 0.5 * sep_acc, 1e-12);
  EXPECT_NEAR(e.force[0] / s.m, -0.5 * sep_acc, 1e-12);
  EXPECT_NEAR(e.force.tail(2).norm() + e.force.segment<2>(1).norm(), 0.0, 1e-12);
  // Bad bare networks are refused.
  EXPECT_THROW(core::SpringNetwork(Eigen::VectorXd::Zero(6), Eigen::Vector2d(1, 1), {{0, 1}}, 1.0),
               std::invalid_argument);
  EXPECT_THROW(core::SpringNetwork(X, Eigen::Vector2d(1, 0), {{0, 1}}, 1.0), std::invalid_argument);
  EXPECT_THROW(core::SpringNetwork(X, Eigen::Vector2d(1, 1), {{0, 2}}, 1.0), std::invalid_argument);
}

TEST(TwoNodeSpring, ExplicitAndImplicitEulerConvergeAtFirstOrder) {
  TwoNodeSpring s(1.0, 50.0, 1.0);
  const double T = 2 * std::numbers::pi / s.omega();  // one period
  struct Case {
    std::string integrator;
    core::RefactorPolicy refactor;
  };
  using core::RefactorPolicy;
  for (const Case& c : {Case{"explicit", RefactorPolicy::kEveryStep},
                        Case{"implicit_euler", RefactorPolicy::kEveryStep},
                        Case{"implicit_euler", RefactorPolicy::kWhenNeeded},
                        Case{"implicit_euler", RefactorPolicy::kNever}}) {
    const solvers::IntegratorOptions o{.linear_solver = "cholmod", .refactor = c.refactor};
    double e[4];
    for (int j = 0; j < 4; ++j) e[j] = worstError(s, c.integrator, o, T / (400 << j), T);
    const std::string what = c.integrator + "/" + core::enumWord(c.refactor);
    // Halving h halves the error.
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(e[j] / e[j + 1], 2.0, 0.1) << what << " " << j;
    // And the error is the size first order predicts, not a fluke of cancellation: about
    // (omega h) times the amplitude over a period, within a factor of a few.
    const double wh = s.omega() * T / 400;
    EXPECT_GT(e[0], 0.1 * wh * kAmplitude) << what;
    EXPECT_LT(e[0], 10 * wh * kAmplitude) << what;
  }
}

TEST(TwoNodeSpring, CvodeMeetsItsTolerance) {
  TwoNodeSpring s(1.0, 50.0, 1.0);
  const double period = 2 * std::numbers::pi / s.omega(), T = 2 * period;
  for (const std::string solver : {"cholmod", "klu"}) {
    double previous = 1;
    for (const double rtol : {1e-4, 1e-6, 1e-8}) {
      const solvers::IntegratorOptions o{.linear_solver = solver,
                                         .refactor = core::RefactorPolicy::kWhenNeeded,
                                         .rtol = rtol,
                                         .atol = rtol};
      // One call over two periods: CVODE's error control over the whole interval.
      const double err = worstError(s, "cvode", o, T, T);
      EXPECT_LT(err, 50 * rtol) << solver << " rtol " << rtol;
      EXPECT_LT(err, previous / 20)
          << solver << " rtol " << rtol;  // and it falls with the tolerance
      previous = err;
    }
  }
}
