// Stiffness assembly against finite differences, the linear-solver family against each other,
// and the integrators' order, conservation and stability.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "core/PressureModel.h"
#include "core/SpringNetwork.h"
#include "geometry/Primitives.h"
#include "solvers/CgProgress.h"
#include "solvers/Integrator.h"
#include "solvers/LinearSolver.h"
#include "solvers/RobotDynamics.h"
#include "support/TestRobots.h"

using namespace softpath;

namespace {

using Ball = test_support::PressureBall;
using test_support::deformed;
using test_support::totalEnergy;

}  // namespace

TEST(RobotDynamics, SpringStiffnessMatchesForceJacobianWhenStretched) {
  Ball b(100.0, 0.0);
  // Every spring stretched: the SPD projection is inactive, so K is the exact Hessian.
  const Eigen::VectorXd X = 1.2 * b.net.restPositions();
  solvers::SparseMatrix K;
  b.dyn.assembleSpringStiffness(X, K);
  auto springForce = [&](const Eigen::VectorXd& Y) {
    Eigen::VectorXd g = Eigen::VectorXd::Zero(Y.size());
    b.net.addElasticGradient(Y, g);
    return Eigen::VectorXd(-g);
  };
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd d = Eigen::VectorXd::Random(X.size());
    const double h = 1e-6;
    const Eigen::VectorXd fd = -(springForce(X + h * d) - springForce(X - h * d)) / (2 * h);
    EXPECT_LT((K * d - fd).norm(), 1e-5 * fd.norm());
  }
  // Symmetric, and rows sum to zero (translations cost nothing).
  EXPECT_LT((Eigen::MatrixXd(K) - Eigen::MatrixXd(K).transpose()).norm(), 1e-9);
  Eigen::VectorXd tx = Eigen::VectorXd::Zero(X.size());
  for (int i = 0; i < b.net.numNodes(); ++i) tx[3 * i] = 1;
  EXPECT_LT((K * tx).norm(), 1e-9);
}

TEST(RobotDynamics, GasRankOneTermMatchesPressureForceJacobianAlongTheGradient) {
  // Along g = dV/dX the pressure force changes by -(nRT/V^2) g (g.d) plus the P H_V d term that
  // vanishes at rest pressure; check the rank-one coefficient at the rest volume.
  Ball b(100.0, 0.0);
  const Eigen::VectorXd X = b.net.restPositions();
  solvers::ForceEvaluation e0;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(X.size());
  b.dyn.evaluate(X, zero, Eigen::VectorXd(), e0);
  const Eigen::VectorXd g = e0.volume_gradient;
  const double h = 1e-6;
  solvers::ForceEvaluation ep, em;
  b.dyn.evaluate(X + h * g, zero, Eigen::VectorXd(), ep);
  b.dyn.evaluate(X - h * g, zero, Eigen::VectorXd(), em);
  Eigen::VectorXd spring_p = Eigen::VectorXd::Zero(X.size()), spring_m = spring_p;
  b.net.addElasticGradient(X + h * g, spring_p);
  b.net.addElasticGradient(X - h * g, spring_m);
  const Eigen::VectorXd gas_jac_g = ((ep.force + spring_p) - (em.force + spring_m)) / (2 * h);
  const Eigen::VectorXd predicted = -b.gas.volumeStiffness(e0.volume) * g * g.dot(g);
  EXPECT_LT((gas_jac_g - predicted).norm(), 1e-4 * predicted.norm());
}

// Contact planes (contact.penalty), of nodes and of faces: the force is minus the gradient of the
// energy they add, and the stiffness is the force's Jacobian; a point on the outer side of its
// plane feels nothing.
TEST(RobotDynamics, ContactPlaneForceAndStiffnessMatchTheirEnergy) {
  Ball b(100.0, 0.0);
  const Eigen::VectorXd X = 1.05 * b.net.restPositions();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(X.size());
  auto force = [&](const Eigen::VectorXd& Y) {
    solvers::ForceEvaluation e;
    b.dyn.evaluate(Y, zero, Eigen::VectorXd(), e);
    return e.force;
  };
  const Eigen::VectorXd f_free = force(X);
  const double E_free = b.dyn.potentialEnergy(X);
  solvers::SparseMatrix K_free;
  b.dyn.assembleSpringStiffness(X, K_free);
  // Node 0 is 0.01 behind its plane, node 1 0.01 in front of its.
  const Eigen::Vector3d n0 = Eigen::Vector3d(1, 2, 2).normalized(), n1 = Eigen::Vector3d(0, 0, 1);
  const Eigen::Vector3d x0 = X.segment<3>(0), x1 = X.segment<3>(3);
  const double k = 5e3;
  b.dyn.setContactPlanes({solvers::ContactPlane::node(0, x0 + 0.01 * n0, n0, k),
                          solvers::ContactPlane::node(1, x1 - 0.01 * n1, n1, k)});
  EXPECT_NEAR(b.dyn.potentialEnergy(X) - E_free, 0.5 * k * 1e-4, 1e-9);
  const Eigen::VectorXd df = force(X) - f_free;
  EXPECT_LT((df.segment<3>(0) - k * 0.01 * n0).norm(), 1e-9)
      << "pushes node 0 out along the normal";
  EXPECT_LT(df.tail(X.size() - 3).norm(), 1e-9) << "node 1 is in front of its plane";
  const double h = 1e-6;
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd d = Eigen::VectorXd::Random(X.size());
    const double dE =
        (b.dyn.potentialEnergy(X + h * d) - b.dyn.potentialEnergy(X - h * d)) / (2 * h);
    EXPECT_NEAR(dE, -force(X).dot(d), 1e-5 * std::abs(dE) + 1e-8) << "force = -dE/dX";
  }
  solvers::SparseMatrix K;
  b.dyn.assembleSpringStiffness(X, K);
  const Eigen::MatrixXd dK = Eigen::MatrixXd(K) - Eigen::MatrixXd(K_free);
  const Eigen::Matrix3d expected = k * n0 * n0.transpose();
  EXPECT_LT((dK.topLeftCorner(3, 3) - expected).norm(), 1e-9);
  EXPECT_LT(dK.norm() - dK.topLeftCorner(3, 3).norm(), 1e-9)
      << "only node 0's diagonal block changes";
  // The same planes from the other side: no force, no energy, no stiffness.
  b.dyn.setContactPlanes({solvers::ContactPlane::node(0, x0 - 0.01 * n0, n0, k)});
  EXPECT_NEAR(b.dyn.potentialEnergy(X), E_free, 1e-12);
  EXPECT_LT((force(X) - f_free).norm(), 1e-12);

  // A face plane (an obstacle feature that must stay outside a robot face) acts on the face's
  // three nodes through the point sum_k w_k x_k: its force is minus its energy's gradient and
  // its stiffness the Jacobian of its force, off-diagonal blocks included.
  const auto& F = b.net.faces();
  const std::array<int, 3> face{F(0, 0), F(0, 1), F(0, 2)};
  const std::array<double, 3> w{0.2, 0.3, 0.5};
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int j = 0; j < 3; ++j) p += w[j] * X.segment<3>(3 * face[j]);
  const Eigen::Vector3d nf = Eigen::Vector3d(-1, 1, 3).normalized();
  b.dyn.setContactPlanes({solvers::ContactPlane::face(face, w, p + 0.02 * nf, nf, k)});
  EXPECT_NEAR(b.dyn.potentialEnergy(X) - E_free, 0.5 * k * 4e-4, 1e-9);
  auto planeForce = [&](const Eigen::VectorXd& Y) {
    b.dyn.setContactPlanes({solvers::ContactPlane::face(face, w, p + 0.02 * nf, nf, k)});
    const Eigen::VectorXd with = force(Y);
    b.dyn.setContactPlanes({});
    return Eigen::VectorXd(with - force(Y));
  };
  const Eigen::VectorXd fp = planeForce(X);
  for (int j = 0; j < 3; ++j)
    EXPECT_LT((fp.segment<3>(3 * face[j]) - k * 0.02 * w[j] * nf).norm(), 1e-9) << "node " << j;
  EXPECT_NEAR(fp.norm(), k * 0.02 * Eigen::Vector3d(w[0], w[1], w[2]).norm(), 1e-9)
      << "only the face's nodes";
  b.dyn.setContactPlanes({solvers::ContactPlane::face(face, w, p + 0.02 * nf, nf, k)});
  solvers::SparseMatrix Kf;
  b.dyn.assembleSpringStiffness(X, Kf);
  const Eigen::MatrixXd dKf = Eigen::MatrixXd(Kf) - Eigen::MatrixXd(K_free);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd d = Eigen::VectorXd::Random(X.size());
    const Eigen::VectorXd fd = -(planeForce(X + h * d) - planeForce(X - h * d)) / (2 * h);
    EXPECT_LT((dKf * d - fd).norm(), 1e-6 * fd.norm());
    b.dyn.setContactPlanes({solvers::ContactPlane::face(face, w, p + 0.02 * nf, nf, k)});
    const double dE =
        (b.dyn.potentialEnergy(X + h * d) - b.dyn.potentialEnergy(X - h * d)) / (2 * h);
    EXPECT_NEAR(dE, -force(X).dot(d), 1e-5 * std::abs(dE) + 1e-8) << "force = -dE/dX";
  }
  b.dyn.setContactPlanes({});
}

TEST(LinearSolvers, AllAgreeOnTheImplicitSystem) {
  Ball b(200.0, 2.0, 2);
  solvers::SparseMatrix K;
  b.dyn.assembleSpringStiffness(deformed(b.net, 1.15), K);
  const double h = 0.01;
  solvers::SparseMatrix A = h * h * K;
  for (int d = 0; d < A.rows(); ++d) A.coeffRef(d, d) += b.dyn.massDiagonal()[d];
  A.makeCompressed();
  const Eigen::VectorXd rhs = Eigen::VectorXd::Random(A.rows());
  Eigen::VectorXd first;  // the first solver's answer: every other gives the same step to 1e-8
  for (const std::string& name : solvers::LinearSolver::names()) {
    auto s = solvers::LinearSolver::create(name);
    s->analyzePattern(A);
    ASSERT_TRUE(s->factorize(A)) << name;
    Eigen::VectorXd x;
    ASSERT_TRUE(s->solve(rhs, x)) << name;
    EXPECT_LT((A * x - rhs).norm(), 1e-8 * rhs.norm()) << name;
    if (first.size() == 0) first = x;
    EXPECT_LT((x - first).norm(), 1e-8 * first.norm()) << name;
    // Second factorisation with new values of the same pattern (symbolic analysis reused).
    solvers::SparseMatrix A2 = A;
    for (int d = 0; d < A2.rows(); ++d) A2.coeffRef(d, d) *= 2.0;
    ASSERT_TRUE(s->factorize(A2)) << name;
    ASSERT_TRUE(s->solve(rhs, x)) << name;
    EXPECT_LT((A2 * x - rhs).norm(), 1e-8 * rhs.norm()) << name;
  }
  EXPECT_THROW(solvers::LinearSolver::create("nope"), std::exception);
}

TEST(LinearSolvers, CholmodReportsAnIndefiniteMatrix) {
  Eigen::SparseMatrix<double> A(2, 2);
  A.insert(0, 0) = 1;
  A.insert(1, 1) = -1;
  A.makeCompressed();
  auto s = solvers::LinearSolver::create("cholmod");
  s->analyzePattern(A);
  EXPECT_FALSE(s->factorize(A));
}

TEST(Integrators, RestStateIsAnEquilibrium) {
  Ball b(200.0, 2.0);
  for (const std::string& name : solvers::Integrator::names()) {
    auto integ = solvers::Integrator::create(name);
    Eigen::VectorXd X = b.net.restPositions(), V = Eigen::VectorXd::Zero(X.size());
    for (int k = 0; k < 10; ++k) ASSERT_TRUE(integ->step(b.dyn, Eigen::VectorXd(), 0.001, X, V).ok);
    EXPECT_LT((X - b.net.restPositions()).norm(), 1e-10) << name;
  }
}

TEST(Integrators, ConserveLinearMomentumWithoutExternalForces) {
  Ball b(200.0, 0.0);
  for (const std::string& name : solvers::Integrator::names()) {
    auto integ = solvers::Integrator::create(name);
    Eigen::VectorXd X = deformed(b.net, 1.2), V = Eigen::VectorXd::Zero(X.size());
    for (int i = 0; i < b.net.numNodes(); ++i)
      V.segment<3>(3 * i) = Eigen::Vector3d(0.5, -0.2, 0.1);
    auto momentum = [&]() {
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      for (int i = 0; i < b.net.numNodes(); ++i) p += b.net.masses()[i] * V.segment<3>(3 * i);
      return p;
    };
    const Eigen::Vector3d p0 = momentum();
    for (int k = 0; k < 50; ++k) ASSERT_TRUE(integ->step(b.dyn, Eigen::VectorXd(), 0.001, X, V).ok);
    EXPECT_LT((momentum() - p0).norm(), 1e-9) << name;
  }
}

TEST(Integrators, ConvergeAtFirstOrder) {
  Ball b(100.0, 1.0, 1);
  const Eigen::VectorXd X0 = deformed(b.net, 1.2);
  const double T = 0.1;
  auto integrate = [&](const std::string& name, double h) {
    auto integ = solvers::Integrator::create(name);
    Eigen::VectorXd X = X0, V = Eigen::VectorXd::Zero(X0.size());
    const int n = static_cast<int>(std::lround(T / h));
    for (int k = 0; k < n; ++k) integ->step(b.dyn, Eigen::VectorXd(), h, X, V);
    return X;
  };
  // Richardson: with x(h) = x* + c h^p, |x(h) - x(h/2)| / |x(h/2) - x(h/4)| = 2^p. cvode's error
  // is set by its tolerances, not by h (test_cvode.cpp checks it against an exact solution).
  for (const std::string& name : solvers::Integrator::names()) {
    if (name == "cvode") continue;
    const Eigen::VectorXd x1 = integrate(name, T / 100), x2 = integrate(name, T / 200),
                          x3 = integrate(name, T / 400), x4 = integrate(name, T / 800);
    const double order1 = std::log2((x1 - x2).norm() / (x2 - x3).norm());
    const double order2 = std::log2((x2 - x3).norm() / (x3 - x4).norm());
    EXPECT_NEAR(order1, 1.0, 0.2) << name;
    EXPECT_NEAR(order2, 1.0, 0.1) << name;
  }
}

TEST(Integrators, ImplicitEulerIsStableWhereExplicitDiverges) {
  // k = 1000 per edge on 42 nodes: explicit is stable only below about 1e-3; take 1/60.
  Ball b(1000.0, 0.0, 1, {.bulk_ratio = 10.0});
  const double h = 1.0 / 60.0;
  const Eigen::VectorXd X0 = deformed(b.net, 1.1), V0 = Eigen::VectorXd::Zero(X0.size());
  const double E0 = totalEnergy(b.dyn, X0, V0);
  auto implicit = solvers::Integrator::create("implicit_euler");
  Eigen::VectorXd X = X0, V = V0;
  for (int k = 0; k < 200; ++k) ASSERT_TRUE(implicit->step(b.dyn, Eigen::VectorXd(), h, X, V).ok);
  EXPECT_LT(totalEnergy(b.dyn, X, V), E0);  // backward Euler dissipates
  const double volume = core::prismVolume(X, b.net.faces());
  EXPECT_NEAR(volume / b.net.restVolume(), 1.0, 0.05);

  auto explicit_ = solvers::Integrator::create("explicit");
  X = X0, V = V0;
  bool blew_up = false;
  for (int k = 0; k < 200 && !blew_up; ++k) {
    const auto s = explicit_->step(b.dyn, Eigen::VectorXd(), h, X, V);
    blew_up = !s.ok || totalEnergy(b.dyn, X, V) > 1e3 * E0;
  }
  EXPECT_TRUE(blew_up);
}

TEST(Integrators, UnknownNameIsAnInputError) {
  EXPECT_THROW(solvers::Integrator::create("rk4"), std::exception);
}

TEST(Integrators, ReusingTheFactorGivesTheSameStepsWithFewerFactorisations) {
  Ball b(200.0, 2.0, 2);
  auto every = solvers::Integrator::create(
      "implicit_euler", {.linear_solver = "cholmod", .refactor = core::RefactorPolicy::kEveryStep});
  auto reuse = solvers::Integrator::create(
      "implicit_euler",
      {.linear_solver = "cholmod", .refactor = core::RefactorPolicy::kWhenNeeded});
  Eigen::VectorXd X1 = deformed(b.net, 1.15), V1 = Eigen::VectorXd::Zero(X1.size());
  Eigen::VectorXd X2 = X1, V2 = V1;
  int factorisations = 0;
  for (int k = 0; k < 100; ++k) {
    ASSERT_TRUE(every->step(b.dyn, Eigen::VectorXd(), 0.0025, X1, V1).ok);
    const auto s = reuse->step(b.dyn, Eigen::VectorXd(), 0.0025, X2, V2);
    ASSERT_TRUE(s.ok);
    factorisations += s.refactored;
  }
  EXPECT_LT((X1 - X2).norm(), 1e-7 * X1.norm());
  EXPECT_LT(factorisations, 50);
  EXPECT_GE(factorisations, 1);
}

TEST(Integrators, ReuseGivesUpOnlyWhenTheResidualCannotReachTheTarget) {
  using solvers::cgCannotReach;
  // Contracting tenfold per iteration from 1, 1e-8 is reached at iteration 8.
  EXPECT_FALSE(cgCannotReach(1, 1e-2, 1e-8, 2, 8, 100));
  // Fifty times short of the target at the cap is still worth the iterations ...
  EXPECT_FALSE(cgCannotReach(1, 1e-2, 2e-10, 2, 8, 100));
  // ... a thousand times is not.
  EXPECT_TRUE(cgCannotReach(1, 1e-2, 1e-11, 2, 8, 100));
  EXPECT_TRUE(cgCannotReach(1, 0.5, 1e-8, 2, 8, 100));    // stalling
  EXPECT_TRUE(cgCannotReach(1, 2, 1e-8, 3, 8, 100));      // growing
  EXPECT_FALSE(cgCannotReach(1, 0.9, 1e-8, 1, 8, 100));   // one iteration is no trend
  EXPECT_FALSE(cgCannotReach(1, 1e-9, 1e-8, 3, 8, 100));  // already there
}

TEST(Integrators, ImplicitEulerEnergyNeverGrowsOnADampedFreeOscillation) {
  Ball b(1000.0, 2.0, 2);
  auto integ = solvers::Integrator::create("implicit_euler");
  for (double h : {1.0 / 1000, 1.0 / 240, 1.0 / 60}) {
    Eigen::VectorXd X = deformed(b.net, 1.15), V = Eigen::VectorXd::Zero(X.size());
    double E = totalEnergy(b.dyn, X, V);
    const double round_off = 1e-12 * E;  // once it has decayed to nothing
    for (int k = 0; k < 200; ++k) {
      ASSERT_TRUE(integ->step(b.dyn, Eigen::VectorXd(), h, X, V).ok);
      const double next = totalEnergy(b.dyn, X, V);
      ASSERT_LE(next, E * (1 + 1e-9) + round_off) << "h=" << h << " step " << k;
      E = next;
    }
  }
}

TEST(LinearSolvers, CholmodMethodsAndCgToleranceAreHonoured) {
  Ball b(200.0, 2.0, 2);
  solvers::SparseMatrix K;
  b.dyn.assembleSpringStiffness(deformed(b.net, 1.15), K);
  solvers::SparseMatrix A = 1e-4 * K;
  for (int d = 0; d < A.rows(); ++d) A.coeffRef(d, d) += b.dyn.massDiagonal()[d];
  A.makeCompressed();
  const Eigen::VectorXd rhs = Eigen::VectorXd::Random(A.rows());
  for (const core::CholmodMode mode :
       {core::CholmodMode::kAuto, core::CholmodMode::kSupernodal, core::CholmodMode::kSimplicial}) {
    auto s = solvers::LinearSolver::create("cholmod", {.cholmod = mode});
    s->analyzePattern(A);
    ASSERT_TRUE(s->factorize(A)) << core::enumWord(mode);
    Eigen::VectorXd x;
    ASSERT_TRUE(s->solve(rhs, x)) << core::enumWord(mode);
    EXPECT_LT((A * x - rhs).norm(), 1e-10 * rhs.norm()) << core::enumWord(mode);
  }
  int iterations[2];
  double tolerance[2] = {1e-4, 1e-12};
  for (int k = 0; k < 2; ++k) {
    auto cg = solvers::LinearSolver::create("cg", {.cg_tolerance = tolerance[k]});
    cg->factorize(A);
    Eigen::VectorXd x;
    ASSERT_TRUE(cg->solve(rhs, x));
    EXPECT_LT((A * x - rhs).norm(), 10 * tolerance[k] * rhs.norm());
    iterations[k] = cg->lastIterations();
  }
  EXPECT_LT(iterations[0], iterations[1]);
  EXPECT_THROW(solvers::LinearSolver::create("cg", {.cg_tolerance = 0.0}), std::exception);
}

TEST(LinearSolvers, CholmodOrdersLargeRobotsWithMetis) {
  // CHOLMOD's default keeps AMD on these surface meshes (its flops per factor entry stay below
  // the 500 at which it would try METIS); METIS halves the factorisation's flops at 10242 nodes
  // and already gives the smaller factor at 2562, so the solver must pick it there.
  Ball b(1000.0, 2.0, 4);
  solvers::SparseMatrix K;
  b.dyn.assembleSpringStiffness(deformed(b.net, 1.05), K);
  solvers::ImplicitStepMatrix A;
  A.assemble(b.dyn, K, 1.0 / 240);
  auto s = solvers::LinearSolver::create("cholmod");
  s->analyzePattern(A.matrix());
  EXPECT_EQ(s->ordering(), "metis");
  ASSERT_TRUE(s->factorize(A.matrix()));
  const Eigen::VectorXd rhs = Eigen::VectorXd::Random(A.matrix().rows());
  Eigen::VectorXd x;
  ASSERT_TRUE(s->solve(rhs, x));
  EXPECT_LT((A.matrix() * x - rhs).norm(), 1e-10 * rhs.norm());
}
