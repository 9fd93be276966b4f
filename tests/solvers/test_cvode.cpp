// The CVODE integrator: its analytic Jacobian against finite differences of the right-hand side,
// the reduced Newton solve against the 6N system it stands for, the error against an exact
// solution as the tolerance shrinks, and its two linear-solver routes against each other.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/Error.h"
#include "core/PressureModel.h"
#include "core/SpringNetwork.h"
#include "core/Volume.h"
#include "geometry/Primitives.h"
#include "solvers/FirstOrderSystem.h"
#include "solvers/Integrator.h"
#include "solvers/RobotDynamics.h"
#include "support/TestRobots.h"

using namespace softpath;

namespace {

using Ball = test_support::PressureBall;
using test_support::deformed;

Eigen::VectorXd stack(const Eigen::VectorXd& X, const Eigen::VectorXd& V) {
  Eigen::VectorXd y(X.size() + V.size());
  y << X, V;
  return y;
}

Eigen::VectorXd gravity(const core::SpringNetwork& net) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(net.numDofs());
  for (int i = 0; i < net.numNodes(); ++i) f[3 * i + 2] = -9.81 * net.masses()[i];
  return f;
}

}  // namespace

TEST(CvodeSystem, JacobianMatchesFiniteDifferencesOfTheRightHandSide) {
  // Where the Jacobian is exact: every spring stretched (the SPD projection is inactive) and the
  // gas at its rest volume (the dropped -P d2V/dx2 term vanishes), with a strong gas so that its
  // rank-one term is a large part of J.
  const core::SpringNetwork probe(geometry::icosphere(1.0, 1), {1.0, 100.0, 0.0});
  Eigen::VectorXd X = 1.2 * probe.restPositions();
  X += 0.01 * Eigen::VectorXd::Random(X.size());
  Ball b(100.0, 1.5, 1, {.nRT = 400.0, .rest_volume = core::prismVolume(X, probe.faces())});
  const Eigen::VectorXd V = Eigen::VectorXd::Random(X.size());
  const Eigen::VectorXd y = stack(X, V);
  solvers::FirstOrderSystem sys(b.dyn);
  sys.setExternal(gravity(b.net));
  sys.linearize(y.data());
  ASSERT_GT(sys.gasStiffness(), 0);
  auto f = [&](const Eigen::VectorXd& at) {
    Eigen::VectorXd out(at.size());
    EXPECT_TRUE(sys.rhs(at.data(), out.data()));
    return out;
  };
  const solvers::SparseMatrix& J = sys.sparseJacobian();
  ASSERT_EQ(J.rows(), y.size());
  const int n = b.net.numDofs();
  for (int trial = 0; trial < 4; ++trial) {
    const Eigen::VectorXd d = Eigen::VectorXd::Random(y.size());
    const double eps = 1e-6;
    const Eigen::VectorXd fd = (f(y + eps * d) - f(y - eps * d)) / (2 * eps);
    const Eigen::VectorXd Jd = sys.applyJacobian(d);
    EXPECT_LT((Jd - fd).norm(), 1e-6 * fd.norm()) << trial;
    // The sparse J (klu route) is J without the gas's rank-one term.
    Eigen::VectorXd gas = Eigen::VectorXd::Zero(y.size());
    const Eigen::VectorXd& g = sys.volumeGradient();
    gas.tail(n) = -(sys.gasStiffness() * g.dot(d.head(n))) * g.cwiseQuotient(b.dyn.massDiagonal());
    EXPECT_LT((J * d + gas - Jd).norm(), 1e-10 * Jd.norm()) << trial;
  }
  // The whole diagonal is stored, so that CVODE forms I - gamma J in place.
  for (int i = 0; i < J.rows(); ++i) {
    const int* inner = J.innerIndexPtr();
    const int* begin = inner + J.outerIndexPtr()[i];
    const int* end = inner + J.outerIndexPtr()[i + 1];
    EXPECT_TRUE(std::binary_search(begin, end, i)) << i;
  }
}

TEST(CvodeSystem, ReducedNewtonSolveSolvesTheFullSystem) {
  Ball b(200.0, 2.0, 2, {.nRT = 600.0});
  solvers::FirstOrderSystem sys(b.dyn);
  const Eigen::VectorXd y = stack(deformed(b.net, 1.15), Eigen::VectorXd::Random(b.net.numDofs()));
  sys.linearize(y.data());
  for (const std::string name : {"cholmod", "ldlt", "cg"}) {
    solvers::ReducedNewtonSolver newton(name);
    // CG stops at a relative residual of 1e-10 of the 3N system, which is larger here.
    const double tol = name == "cg" ? 1e-5 : 1e-9;
    for (const double gamma : {1e-5, 1e-3, 0.02}) {
      ASSERT_TRUE(newton.factorize(sys, gamma)) << name;
      const Eigen::VectorXd r = Eigen::VectorXd::Random(y.size());
      Eigen::VectorXd z(y.size());
      ASSERT_TRUE(newton.solve(sys, r.data(), z.data())) << name;
      const Eigen::VectorXd residual = z - gamma * sys.applyJacobian(z) - r;
      EXPECT_LT(residual.norm(), tol * r.norm()) << name << " gamma " << gamma;
      // In place too: r and z may be the same array.
      Eigen::VectorXd w = r;
      ASSERT_TRUE(newton.solve(sys, w.data(), w.data()));
      EXPECT_LT((w - z).norm(), tol * z.norm()) << name;
    }
  }
  EXPECT_THROW(solvers::ReducedNewtonSolver("lu"), core::InputError);
}

// An undamped icosahedron without gas breathing in its symmetric mode: every node moves along
// its radius, every spring keeps its direction, so the motion is exactly harmonic,
// X(t) = (1 + a cos wt) X0, with w from the spring force of a uniform stretch.
TEST(Cvode, MeetsItsToleranceOnAnExactSolution) {
  Ball b(100.0, 0.0, 0, {.nRT = 0.0});
  const Eigen::VectorXd X0 = b.net.restPositions();
  const double m = b.net.masses()[0];
  ASSERT_NEAR(b.net.masses().maxCoeff(), b.net.masses().minCoeff(), 1e-12);
  solvers::ForceEvaluation e;
  const double a = 0.1;
  b.dyn.evaluate((1 + a) * X0, Eigen::VectorXd::Zero(X0.size()), Eigen::VectorXd(), e);
  const double w = std::sqrt(-e.force.dot(X0) / (m * a * X0.squaredNorm()));
  ASSERT_LT((e.force + w * w * m * a * X0).norm(), 1e-9 * e.force.norm());  // purely radial, linear

  const double period = 2 * std::numbers::pi / w, T = 2 * period;
  auto error = [&](const std::string& solver, double rtol, double h,
                   const std::string& integrator = "cvode") {
    auto integ =
        solvers::Integrator::create(integrator, {.linear_solver = solver,
                                                 .refactor = core::RefactorPolicy::kWhenNeeded,
                                                 .rtol = rtol,
                                                 .atol = rtol});
    Eigen::VectorXd X = (1 + a) * X0, V = Eigen::VectorXd::Zero(X0.size());
    double worst = 0;
    const int steps = static_cast<int>(std::lround(T / h));
    for (int k = 1; k <= steps; ++k) {
      EXPECT_TRUE(integ->step(b.dyn, Eigen::VectorXd(), h, X, V).ok);
      worst = std::max(worst, (X - (1 + a * std::cos(w * k * h)) * X0).lpNorm<Eigen::Infinity>());
    }
    return worst;
  };
  for (const std::string solver : {"cholmod", "klu"}) {
    // One call over both periods: CVODE's own error control over the whole interval.
    // Then planner steps of a twentieth of a period. Nothing changes the state between them, so
    // CVODE goes on across them, its internal steps capped at h; its velocity tolerance of
    // atol / h lets every step move a node by about the tolerance, so the error after K steps is
    // up to K times larger. It falls with the tolerance, if less than in proportion (at least 20
    // times per factor 1000, against 50 for the single call).
    for (const double h : {T, period / 20}) {
      const double steps = std::lround(T / h);
      double previous = std::numeric_limits<double>::infinity();
      for (const double rtol : {1e-3, 1e-6, 1e-9}) {
        const double err = error(solver, rtol, h);
        EXPECT_LT(err, 50 * steps * rtol) << solver << " h " << h << " rtol " << rtol;
        EXPECT_LT(err, previous / (steps > 1 ? 20 : 50))
            << solver << " h " << h << " rtol " << rtol;
        previous = err;
      }
    }
    // The comparison of docs/performance.md: at the same planner step, cvode at its default
    // tolerance (1e-4) is many times more accurate than implicit Euler (measured: 1.1e-3 against
    // 7.3e-2 of the amplitude 0.1), so "cvode within 3x of implicit_euler per simulated second"
    // is at no less accuracy.
    const double h = period / 20;
    const double cvode = error(solver, 1e-4, h),
                 implicit = error("cholmod", 1e-4, h, "implicit_euler");
    EXPECT_LT(4 * cvode, implicit)
        << solver << ": cvode " << cvode << ", implicit_euler " << implicit;
  }
}

TEST(Cvode, CholmodAndKluRoutesGiveTheSameTrajectory) {
  // A mildly deformed, damped ball with a gas, falling: smooth enough that the tolerance, not
  // the chaos of undamped fast modes, sets the difference.
  Ball b(200.0, 2.0, 1, {.nRT = 0.0});
  const double nRT =
      core::PressureModel::autoNRT(4.0, 200.0, b.net.characteristicRadius(), b.net.restVolume());
  const core::PressureModel gas(nRT, b.net.restVolume());
  const solvers::RobotDynamics dyn(b.net, gas, 2.0);
  const Eigen::VectorXd F = gravity(b.net);
  const int steps = 100;
  // restart: every planner step from a new integrator, as after a contact (a step from a changed
  // state is that of a new integrator: EveryStepStartsAfreshFromTheGivenState); otherwise CVODE
  // goes on across the planner steps.
  auto run = [&](const std::string& solver, double rtol, bool restart) {
    const solvers::IntegratorOptions o{.linear_solver = solver,
                                       .refactor = core::RefactorPolicy::kWhenNeeded,
                                       .rtol = rtol,
                                       .atol = rtol};
    auto integ = solvers::Integrator::create("cvode", o);
    Eigen::VectorXd X = deformed(b.net, 1.02), V = Eigen::VectorXd::Zero(X.size());
    for (int k = 0; k < steps; ++k) {
      if (restart) integ = solvers::Integrator::create("cvode", o);
      EXPECT_TRUE(integ->step(dyn, F, 0.0025, X, V).ok) << solver;
    }
    return X;
  };
  const Eigen::VectorXd reference = run("cholmod", 1e-9, false);
  for (const bool restart : {true, false}) {
    for (const double rtol : {1e-4, 1e-6}) {
      const Eigen::VectorXd c = run("cholmod", rtol, restart), k = run("klu", rtol, restart);
      const double ec = (c - reference).lpNorm<Eigen::Infinity>(),
                   ek = (k - reference).lpNorm<Eigen::Infinity>();
      // Each within about the tolerance per step of the accurate trajectory.
      EXPECT_LT(ec, 10 * steps * rtol) << rtol << " restart " << restart;
      EXPECT_LT(ek, 10 * steps * rtol) << rtol << " restart " << restart;
      // Restarted, the two take the same internal steps and are closer to each other than to
      // it: the routes differ only in how the Newton systems are solved. Going on, each route's
      // Newton convergence also steers its own step sizes, and they part by the tolerance.
      if (restart) {
        EXPECT_LT((c - k).lpNorm<Eigen::Infinity>(), 0.5 * std::max(ec, ek)) << rtol;
      }
    }
  }
}

TEST(Cvode, EveryStepStartsAfreshFromTheGivenState) {
  // The contact resolver changes (X, V) between steps; a used integrator must then step exactly
  // like a new one from the corrected state.
  Ball b(200.0, 2.0, 1, {.nRT = 300.0});
  const Eigen::VectorXd F = gravity(b.net);
  for (const std::string solver : {"cholmod", "klu"}) {
    auto used = solvers::Integrator::create("cvode", {.linear_solver = solver,
                                                      .refactor = core::RefactorPolicy::kWhenNeeded,
                                                      .rtol = 1e-5,
                                                      .atol = 1e-5});
    Eigen::VectorXd X = deformed(b.net, 1.1), V = Eigen::VectorXd::Zero(X.size());
    for (int k = 0; k < 10; ++k) ASSERT_TRUE(used->step(b.dyn, F, 0.0025, X, V).ok);
    V *= -0.5;  // a velocity correction as after a contact
    Eigen::VectorXd X2 = X, V2 = V;
    ASSERT_TRUE(used->step(b.dyn, F, 0.0025, X, V).ok);
    auto fresh =
        solvers::Integrator::create("cvode", {.linear_solver = solver,
                                              .refactor = core::RefactorPolicy::kWhenNeeded,
                                              .rtol = 1e-5,
                                              .atol = 1e-5});
    ASSERT_TRUE(fresh->step(b.dyn, F, 0.0025, X2, V2).ok);
    EXPECT_LT((X - X2).norm(), 1e-10 * X.norm()) << solver;
    EXPECT_LT((V - V2).norm(), 1e-8 * V.norm()) << solver;
  }
}

TEST(Cvode, GoesOnAcrossPlannerStepsWhileNothingChangesTheState) {
  // A falling ball that nothing touches: CVODE keeps its order, step size and Newton matrix from
  // one planner step to the next, with far fewer factorisations than a restart every step, and
  // stays as accurate.
  Ball b(200.0, 2.0, 1, {.nRT = 300.0});
  const Eigen::VectorXd F = gravity(b.net);
  const double rtol = 1e-5;
  const int steps = 40;
  for (const std::string solver : {"cholmod", "klu"}) {
    const solvers::IntegratorOptions o{.linear_solver = solver,
                                       .refactor = core::RefactorPolicy::kWhenNeeded,
                                       .rtol = rtol,
                                       .atol = rtol};
    struct Run {
      Eigen::VectorXd X;
      int iterations = 0, factorizations = 0;
    };
    auto run = [&](bool restart) {
      auto integ = solvers::Integrator::create("cvode", o);
      Run r{deformed(b.net, 1.05)};
      Eigen::VectorXd V = Eigen::VectorXd::Zero(r.X.size());
      for (int k = 0; k < steps; ++k) {
        if (restart) integ = solvers::Integrator::create("cvode", o);
        const solvers::StepStats ss = integ->step(b.dyn, F, 0.0025, r.X, V);
        EXPECT_TRUE(ss.ok);
        r.iterations += ss.solver_iterations;
        r.factorizations += ss.refactored;
      }
      return r;
    };
    const Run on = run(false), restarted = run(true);
    EXPECT_EQ(restarted.factorizations, steps) << solver;
    EXPECT_LT(on.factorizations, steps / 4) << solver;
    EXPECT_LT(on.iterations, restarted.iterations) << solver;
    EXPECT_LT((on.X - restarted.X).lpNorm<Eigen::Infinity>(), 10 * steps * rtol) << solver;
  }
}

TEST(Cvode, IsImplicitAndStableAtLargeSteps) {
  // As for implicit Euler: k = 1000 per edge, where the explicit scheme needs h < 1e-3.
  Ball b(1000.0, 0.0, 1, {.nRT = 0.0});
  const double nRT =
      core::PressureModel::autoNRT(10.0, 1000.0, b.net.characteristicRadius(), b.net.restVolume());
  const core::PressureModel gas(nRT, b.net.restVolume());
  const solvers::RobotDynamics dyn(b.net, gas, 0.0);
  auto integ = solvers::Integrator::create("cvode");
  EXPECT_TRUE(integ->caps().implicit);
  EXPECT_TRUE(integ->caps().uses_linear_solver);
  Eigen::VectorXd X = deformed(b.net, 1.1), V = Eigen::VectorXd::Zero(X.size());
  for (int k = 0; k < 20; ++k)
    ASSERT_TRUE(integ->step(dyn, Eigen::VectorXd(), 1.0 / 60.0, X, V).ok);
  EXPECT_NEAR(core::prismVolume(X, b.net.faces()) / b.net.restVolume(), 1.0, 0.05);
}

TEST(Cvode, RejectsBadOptions) {
  EXPECT_THROW(solvers::Integrator::create("cvode", {.linear_solver = "lu"}), core::InputError);
  EXPECT_THROW(solvers::Integrator::create("cvode", {.linear_solver = "cholmod",
                                                     .refactor = core::RefactorPolicy::kWhenNeeded,
                                                     .rtol = 0.0,
                                                     .atol = 1e-4}),
               core::InputError);
  EXPECT_THROW(solvers::Integrator::create("cvode", {.linear_solver = "cholmod",
                                                     .refactor = core::RefactorPolicy::kWhenNeeded,
                                                     .rtol = 1e-4,
                                                     .atol = -1.0}),
               core::InputError);
  EXPECT_NO_THROW(solvers::Integrator::create("cvode", {.linear_solver = "klu"}));
  EXPECT_NO_THROW(solvers::Integrator::create("cvode", {.linear_solver = "ldlt"}));
  // KLU is CVODE's: implicit Euler solves 3N SPD systems.
  EXPECT_THROW(solvers::Integrator::create("implicit_euler", {.linear_solver = "klu"}),
               core::InputError);
}
