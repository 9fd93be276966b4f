// refactor: never, the constant prefactored matrix (M + h C + h^2 L) (x) I_3 of Liu et al. 2013
// with the exact nonlinear residual: close to the Newton step of every_step, one factorisation
// per robot and h, and dissipative and stable at large steps, also once the robot has turned.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <utility>

#include "core/Error.h"
#include "core/Volume.h"
#include "solvers/Integrator.h"
#include "support/ConvergedBackwardEuler.h"
#include "support/TestRobots.h"

using namespace softpath;

namespace {

using Ball = test_support::PressureBall;
using test_support::deformed;
using test_support::totalEnergy;

Eigen::VectorXd rotated(const Eigen::VectorXd& X, const Eigen::Matrix3d& R) {
  Eigen::VectorXd out(X.size());
  for (Eigen::Index i = 0; i < X.size() / 3; ++i) out.segment<3>(3 * i) = R * X.segment<3>(3 * i);
  return out;
}

solvers::IntegratorOptions policy(const char* refactor, const char* solver = "cholmod") {
  return {.linear_solver = solver,
          .refactor = core::enumFromWord<core::RefactorPolicy>(refactor).value()};
}

}  // namespace

TEST(RefactorNever, SpringLaplacianBoundsTheSpringHessian) {
  // L (x) I_3 - K(X) is positive semidefinite at any state: stretched, compressed, turned.
  Ball b(200.0, 2.0, 1);
  const solvers::SparseMatrix L = b.dyn.springLaplacian();
  ASSERT_EQ(L.rows(), b.net.numNodes());
  Eigen::MatrixXd LI = Eigen::MatrixXd::Zero(b.net.numDofs(), b.net.numDofs());
  for (int i = 0; i < L.outerSize(); ++i)
    for (solvers::SparseMatrix::InnerIterator it(L, i); it; ++it)
      for (int c = 0; c < 3; ++c) LI(3 * it.row() + c, 3 * it.col() + c) = it.value();
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  for (const Eigen::VectorXd& X : {Eigen::VectorXd(1.3 * b.net.restPositions()),
                                   deformed(b.net, 0.8), rotated(deformed(b.net, 1.2), R)}) {
    solvers::SparseMatrix K;
    b.dyn.assembleSpringStiffness(X, K);
    const Eigen::VectorXd eig =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(LI - Eigen::MatrixXd(K)).eigenvalues();
    EXPECT_GT(eig.minCoeff(), -1e-9 * L.diagonal().maxCoeff());
  }
}

TEST(RefactorNever, AgreesWithEveryStepOnASmallDeformation) {
  Ball b(200.0, 2.0, 2);
  const Eigen::VectorXd X0 = deformed(b.net, 1.02);
  const double amplitude = (X0 - b.net.restPositions()).norm();
  auto every = solvers::Integrator::create("implicit_euler", policy("every_step"));
  auto never = solvers::Integrator::create("implicit_euler", policy("never"));
  auto never_ldlt = solvers::Integrator::create("implicit_euler", policy("never", "ldlt"));
  Eigen::VectorXd X1 = X0, V1 = Eigen::VectorXd::Zero(X0.size()), X2 = X1, V2 = V1, X3 = X1,
                  V3 = V1;
  double worst = 0, moved = 0;
  for (int k = 0; k < 200; ++k) {
    ASSERT_TRUE(every->step(b.dyn, Eigen::VectorXd(), 0.0025, X1, V1).ok);
    ASSERT_TRUE(never->step(b.dyn, Eigen::VectorXd(), 0.0025, X2, V2).ok);
    ASSERT_TRUE(never_ldlt->step(b.dyn, Eigen::VectorXd(), 0.0025, X3, V3).ok);
    worst = std::max(worst, (X1 - X2).norm());
    moved = std::max(moved, (X1 - X0).norm());
    EXPECT_LT((X2 - X3).norm(), 1e-9 * X2.norm());  // the solver behind the factor does not matter
  }
  ASSERT_GT(moved, 0.5 * amplitude);  // it did oscillate
  EXPECT_LT(worst, 0.01 * amplitude);
}

TEST(RefactorNever, StepIsTheConvergedBackwardEulerStep) {
  // From a deformed, turning state, one step against backward Euler solved to round-off by damped
  // Newton (support/ConvergedBackwardEuler.h, independent of the integrator). every_step, one
  // linearised Newton step, is the contrast: its error is what linearisation costs, and it is what
  // a chord iteration stopped too early or on the wrong residual would look like.
  Ball b(1000.0, 2.0, 2);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 0).normalized()).toRotationMatrix();
  const Eigen::VectorXd X0 = rotated(deformed(b.net, 1.1), R);
  Eigen::VectorXd V0(X0.size());
  const Eigen::Vector3d spin(1.0, 0, 3.0), drift(0, 0, -0.5);
  for (int i = 0; i < b.net.numNodes(); ++i)
    V0.segment<3>(3 * i) = drift + spin.cross(Eigen::Vector3d(X0.segment<3>(3 * i)));
  Eigen::VectorXd gravity(X0.size());
  for (int i = 0; i < b.net.numNodes(); ++i)
    gravity.segment<3>(3 * i) = b.net.masses()[i] * Eigen::Vector3d(0, 0, -9.81);
  // The tolerance is what the iteration reaches within its cap: at h = 1/240 it converges (2e-5
  // measured), at 1/60 it ends at the cap (2e-3). Plain, unconjugated chord steps miss both
  // (7e-3 and 2e-2), a linearised step by more (every_step: 2e-2 and 0.2).
  for (const std::pair<double, double>& c :
       {std::pair{1.0 / 240, 1e-4}, std::pair{1.0 / 60, 5e-3}}) {
    const double h = c.first, tolerance = c.second;
    const test_support::ConvergedStep ref =
        test_support::convergedBackwardEuler(b.dyn, gravity, h, X0, V0);
    ASSERT_TRUE(ref.ok) << "h=" << h << " residual " << ref.residual;
    const double change = (ref.W - V0).norm();
    auto error = [&](const char* refactor) {
      auto integ = solvers::Integrator::create("implicit_euler", policy(refactor));
      Eigen::VectorXd X = X0, V = V0;
      EXPECT_TRUE(integ->step(b.dyn, gravity, h, X, V).ok);
      EXPECT_LT((X - (X0 + h * V)).norm(), 1e-12 * X.norm());  // positions follow the new velocity
      return (V - ref.W).norm() / change;
    };
    const double never = error("never"), every = error("every_step");
    EXPECT_LT(never, tolerance) << "h=" << h;
    EXPECT_GT(every, 10 * never) << "h="
                                 << h;  // the test tells a linearised step from the converged one
  }
}

TEST(RefactorNever, FactorisesOncePerRobotAndStep) {
  Ball b(1000.0, 2.0, 2), other(500.0, 1.0, 1);
  auto integ = solvers::Integrator::create("implicit_euler", policy("never"));
  Eigen::VectorXd X = deformed(b.net, 1.1), V = Eigen::VectorXd::Zero(X.size());
  int factorisations = 0;
  for (int k = 0; k < 300; ++k) {
    const auto s = integ->step(b.dyn, Eigen::VectorXd(), 1.0 / 240, X, V);
    ASSERT_TRUE(s.ok);
    EXPECT_GE(s.solver_iterations, k == 0 ? 2 : 0);
    factorisations += s.refactored;
  }
  EXPECT_EQ(factorisations, 1);
  // A new h or a new robot needs its own matrix.
  ASSERT_TRUE(integ->step(b.dyn, Eigen::VectorXd(), 1.0 / 120, X, V).refactored);
  EXPECT_FALSE(integ->step(b.dyn, Eigen::VectorXd(), 1.0 / 120, X, V).refactored);
  Eigen::VectorXd Y = other.net.restPositions(), W = Eigen::VectorXd::Zero(Y.size());
  EXPECT_TRUE(integ->step(other.dyn, Eigen::VectorXd(), 1.0 / 120, Y, W).refactored);
  // With every_step, for contrast, every step factorises.
  auto every = solvers::Integrator::create("implicit_euler", policy("every_step"));
  X = deformed(b.net, 1.1), V.setZero();
  for (int k = 0; k < 5; ++k)
    EXPECT_TRUE(every->step(b.dyn, Eigen::VectorXd(), 1.0 / 240, X, V).refactored);
}

TEST(RefactorNever, EnergyNeverGrowsOnADampedFreeOscillation) {
  Ball b(1000.0, 2.0, 2);
  for (double h : {1.0 / 1000, 1.0 / 240, 1.0 / 60, 1.0 / 15}) {
    auto integ = solvers::Integrator::create("implicit_euler", policy("never"));
    Eigen::VectorXd X = deformed(b.net, 1.15), V = Eigen::VectorXd::Zero(X.size());
    double E = totalEnergy(b.dyn, X, V);
    const double E0 = E, round_off = 1e-12 * E;
    for (int k = 0; k < 200; ++k) {
      ASSERT_TRUE(integ->step(b.dyn, Eigen::VectorXd(), h, X, V).ok);
      const double next = totalEnergy(b.dyn, X, V);
      ASSERT_LE(next, E * (1 + 1e-9) + round_off) << "h=" << h << " step " << k;
      E = next;
    }
    EXPECT_LT(E, 0.5 * E0) << "h=" << h;  // and it does dissipate
  }
}

TEST(RefactorNever, StableAtLargeStepsOnceTheRobotHasTurned) {
  // Turned by 90 degrees and spinning, stiff springs and gas: the constant matrix stays an upper
  // bound of the stiffness, so a large step cannot blow up.
  Ball b(1000.0, 0.5, 2, {.bulk_ratio = 10.0});
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  const Eigen::VectorXd X0 = rotated(deformed(b.net, 1.2), R);
  Eigen::VectorXd V0(X0.size());
  const Eigen::Vector3d spin(0, 0, 6.0);
  for (int i = 0; i < b.net.numNodes(); ++i)
    V0.segment<3>(3 * i) = spin.cross(Eigen::Vector3d(X0.segment<3>(3 * i)));
  const double E0 = totalEnergy(b.dyn, X0, V0);
  for (double h : {1.0 / 60, 1.0 / 10}) {
    auto integ = solvers::Integrator::create("implicit_euler", policy("never"));
    Eigen::VectorXd X = X0, V = V0;
    for (int k = 0; k < 100; ++k)
      ASSERT_TRUE(integ->step(b.dyn, Eigen::VectorXd(), h, X, V).ok) << h;
    EXPECT_LT(totalEnergy(b.dyn, X, V), E0) << h;
    EXPECT_NEAR(core::prismVolume(X, b.net.faces()) / b.net.restVolume(), 1.0, 0.1) << h;
    EXPECT_LT(b.net.maxEdgeStrain(X), 0.3) << h;
  }
}

TEST(RefactorNever, NeedsADirectSolver) {
  EXPECT_THROW(solvers::Integrator::create("implicit_euler", policy("never", "cg")),
               core::InputError);
  EXPECT_NO_THROW(solvers::Integrator::create("implicit_euler", policy("never", "ldlt")));
}
