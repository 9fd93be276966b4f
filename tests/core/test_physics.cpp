// Energies, volumes and pressure forces of core/ against finite differences and closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Eigenvalues>

#include "core/Limits.h"
#include "core/PressureModel.h"
#include "core/SpringKernels.h"
#include "core/SpringNetwork.h"
#include "core/Volume.h"

using namespace softpath::core;

namespace {

// Regular octahedron of circumradius r: 6 vertices, 8 outward faces.
TriangleMesh octahedron(double r) {
  TriangleMesh m;
  m.V.resize(6, 3);
  m.V << r, 0, 0, -r, 0, 0, 0, r, 0, 0, -r, 0, 0, 0, r, 0, 0, -r;
  m.F.resize(8, 3);
  m.F << 0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5;
  return m;
}

Eigen::VectorXd perturbed(const Eigen::VectorXd& X, double amount, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amount, amount);
  Eigen::VectorXd Y = X;
  for (int i = 0; i < Y.size(); ++i) Y[i] += u(rng);
  return Y;
}

template <class F>
Eigen::VectorXd finiteDifferenceGradient(F f, const Eigen::VectorXd& X, double h = 1e-6) {
  Eigen::VectorXd g(X.size());
  for (int i = 0; i < X.size(); ++i) {
    Eigen::VectorXd a = X, b = X;
    a[i] += h;
    b[i] -= h;
    g[i] = (f(a) - f(b)) / (2 * h);
  }
  return g;
}

}  // namespace

TEST(SpringKernels, ForceIsMinusEnergyGradient) {
  const Eigen::Vector3d xi(0.1, -0.2, 0.3);
  for (double L : {0.5, 1.0, 2.0}) {
    const Eigen::Vector3d xj(1.0, 0.4, -0.2);
    Eigen::Vector3d fd;
    for (int a = 0; a < 3; ++a) {
      Eigen::Vector3d p = xj, m = xj;
      p[a] += 1e-6;
      m[a] -= 1e-6;
      fd[a] = -(springEnergy(xi, p, L, 7.0) - springEnergy(xi, m, L, 7.0)) / 2e-6;
    }
    EXPECT_LT((springForceOnJ(xi, xj, L, 7.0) - fd).norm(), 1e-7) << "L=" << L;
  }
}

TEST(SpringKernels, HessianMatchesForceJacobian) {
  const Eigen::Vector3d xi(0.1, -0.2, 0.3), xj(1.0, 0.4, -0.2);
  for (double L : {0.5, 1.0, 2.0}) {  // stretched and compressed
    Eigen::Matrix3d fd;
    for (int a = 0; a < 3; ++a) {
      Eigen::Vector3d p = xj, m = xj;
      p[a] += 1e-6;
      m[a] -= 1e-6;
      fd.col(a) = -(springForceOnJ(xi, p, L, 7.0) - springForceOnJ(xi, m, L, 7.0)) / 2e-6;
    }
    EXPECT_LT((springHessian(xi, xj, L, 7.0, false) - fd).norm(), 1e-6) << "L=" << L;
    // The projected Hessian is positive semi-definite, and equal to the exact one when stretched.
    const Eigen::Matrix3d P = springHessian(xi, xj, L, 7.0, true);
    EXPECT_GE(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(P).eigenvalues().minCoeff(), -1e-12);
    if (L < (xj - xi).norm()) {
      EXPECT_LT((P - fd).norm(), 1e-6);
    }
  }
}

TEST(SpringNetwork, ElasticGradientMatchesFiniteDifferences) {
  const TriangleMesh m = octahedron(1.0);
  SpringNetwork net(m, {2.0, 50.0, 0.3});
  EXPECT_EQ(net.numEdgeSprings(), 12);
  EXPECT_EQ(static_cast<int>(net.springs().size()), 24);  // 12 edges + 12 bending springs
  EXPECT_NEAR(net.totalMass(), 2.0, 1e-12);
  const Eigen::VectorXd X = perturbed(net.restPositions(), 0.2, 3);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(X.size());
  net.addElasticGradient(X, g);
  const Eigen::VectorXd fd =
      finiteDifferenceGradient([&](const Eigen::VectorXd& Y) { return net.elasticEnergy(Y); }, X);
  EXPECT_LT((g - fd).norm(), 1e-6 * (1 + fd.norm()));
  EXPECT_NEAR(net.elasticEnergy(net.restPositions()), 0.0, 1e-20);
}

TEST(Volume, PrismVolumeOfOctahedronAndTranslationInvariance) {
  const TriangleMesh m = octahedron(1.5);
  const Eigen::VectorXd X = stackPositions(m);
  EXPECT_NEAR(prismVolume(X, m.F), 4.0 / 3.0 * std::pow(1.5, 3), 1e-12);
  Eigen::VectorXd Y = X;
  for (int i = 0; i < 6; ++i) Y.segment<3>(3 * i) += Eigen::Vector3d(3, -2, 7);
  EXPECT_NEAR(prismVolume(Y, m.F), prismVolume(X, m.F), 1e-11);
}

TEST(Volume, GradientMatchesFiniteDifferencesAndFaceAreaNormals) {
  const TriangleMesh m = octahedron(1.0);
  const Eigen::VectorXd X = perturbed(stackPositions(m), 0.25, 11);
  const Eigen::VectorXd g = prismVolumeGradient(X, m.F);
  const Eigen::VectorXd fd =
      finiteDifferenceGradient([&](const Eigen::VectorXd& Y) { return prismVolume(Y, m.F); }, X);
  EXPECT_LT((g - fd).norm(), 1e-8);
  // On a closed surface dV/dx_i equals the sum of A_f n_f / 3 over the faces of i.
  Eigen::VectorXd an = Eigen::VectorXd::Zero(X.size());
  for (int f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d a = X.segment<3>(3 * m.F(f, 0)), b = X.segment<3>(3 * m.F(f, 1)),
                          c = X.segment<3>(3 * m.F(f, 2));
    for (int k = 0; k < 3; ++k) an.segment<3>(3 * m.F(f, k)) += (b - a).cross(c - a) / 6.0;
  }
  EXPECT_LT((g - an).norm(), 1e-12);
}

TEST(PressureModel, ForcesAreMinusPotentialGradientAndRestIsEquilibrium) {
  const TriangleMesh m = octahedron(1.0);
  const Eigen::VectorXd X0 = stackPositions(m);
  const double V0 = prismVolume(X0, m.F);
  const PressureModel gas(PressureModel::autoNRT(4.0, 100.0, 1.0, V0), V0);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(X0.size()), g(X0.size());
  gas.addForces(X0, m.F, f, g);
  EXPECT_LT(f.norm(), 1e-12);  // gauge pressure: no force at rest

  const Eigen::VectorXd X = perturbed(X0, 0.2, 5);
  f.setZero();
  const double V = gas.addForces(X, m.F, f, g);
  EXPECT_NEAR(V, prismVolume(X, m.F), 1e-12);
  const Eigen::VectorXd fd = finiteDifferenceGradient(
      [&](const Eigen::VectorXd& Y) { return gas.potential(prismVolume(Y, m.F)); }, X);
  EXPECT_LT((f + fd).norm(), 1e-6 * (1 + fd.norm()));
  // Compressed gas pushes outward: the gauge pressure has the sign of V0 - V.
  EXPECT_GT(gas.gaugePressure(0.9 * V0), 0);
  EXPECT_LT(gas.gaugePressure(1.1 * V0), 0);
  EXPECT_NEAR(gas.relativePressureChange(0.8 * V0), 0.25, 1e-12);
  EXPECT_NEAR(gas.nRT() / V0, 400.0, 1e-9);  // bulk modulus = 4 k / R
}

TEST(Limits, ReportsWhichLimitBroke) {
  const TriangleMesh m = octahedron(1.0);
  SpringNetwork net(m, {1.0, 100.0, 0.0});
  const PressureModel gas(10.0, net.restVolume());
  LimitsConfig limits;
  limits.max_strain = 0.3;
  limits.max_pressure_change = 0.2;
  EXPECT_TRUE(checkLimits(net, gas, net.restPositions(), limits).ok());
  Eigen::VectorXd X = net.restPositions();
  X.segment<3>(0) *= 1.7;  // stretches the four edges at vertex 0 by 39%
  const LimitCheck strained = checkLimits(net, gas, X, limits);
  EXPECT_EQ(strained.violation, LimitViolation::Strain);
  EXPECT_GT(strained.max_strain, 0.3);
  EXPECT_EQ(toString(strained.violation), "max_strain");
  // Uniform scaling by 0.93: strain 0.07 but volume 0.80 of rest: pressure change 0.25.
  const LimitCheck squeezed = checkLimits(net, gas, 0.93 * net.restPositions(), limits);
  EXPECT_EQ(squeezed.violation, LimitViolation::Pressure);
  EXPECT_EQ(checkLimits(net, gas, -1.0 * net.restPositions(), limits).violation,
            LimitViolation::Inverted);
}
