// The open rod (core/RodKernels.h, core/Rod.h): the bending energy's gradient and Hessian
// against finite differences, its projection, rigid motions storing nothing, the curvature of a
// circle, the energy of a bent rod converging to the continuous EI/2 integral of kappa^2 at any
// segment count, and the rod network's energy, gradient, masses and refusals.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "core/Rod.h"
#include "core/RodKernels.h"

namespace {

using Vec3 = Eigen::Vector3d;
using Hinge = std::array<Vec3, 3>;
namespace core = softpath::core;

double energy(const Hinge& x, double a) { return core::rodBendingEnergy(x[0], x[1], x[2], a); }

Eigen::Matrix<double, 9, 1> gradient(const Hinge& x, double a) {
  const auto g = core::rodBendingGradient(x[0], x[1], x[2], a);
  Eigen::Matrix<double, 9, 1> out;
  for (int k = 0; k < 3; ++k) out.segment<3>(3 * k) = g[k];
  return out;
}

// Random hinges with edge lengths 0.3 to 1.5 and turning angles up to about 120 degrees.
std::vector<Hinge> hinges() {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1), len(0.3, 1.5), ang(0.0, 2.1);
  std::vector<Hinge> out;
  for (int s = 0; s < 30; ++s) {
    const Vec3 x1(u(rng), u(rng), u(rng));
    const Vec3 d0 = Vec3(u(rng), u(rng), u(rng)).normalized();
    const Vec3 axis = d0.cross(Vec3(u(rng), u(rng), u(rng))).normalized();
    const Vec3 d1 = Eigen::AngleAxisd(ang(rng), axis) * d0;
    out.push_back({x1 - len(rng) * d0, x1, x1 + len(rng) * d1});
  }
  return out;
}

constexpr double kCoefficient = 0.7;

TEST(RodKernels, GradientMatchesFiniteDifferencesOfTheEnergy) {
  for (const Hinge& x : hinges()) {
    const auto g = gradient(x, kCoefficient);
    const double h = 1e-6;
    for (int i = 0; i < 9; ++i) {
      Hinge p = x, q = x;
      p[i / 3][i % 3] += h;
      q[i / 3][i % 3] -= h;
      const double fd = (energy(p, kCoefficient) - energy(q, kCoefficient)) / (2 * h);
      EXPECT_NEAR(g[i], fd, 1e-6 * (1 + g.cwiseAbs().maxCoeff())) << "component " << i;
    }
  }
}

TEST(RodKernels, HessianMatchesFiniteDifferencesOfTheGradient) {
  for (const Hinge& x : hinges()) {
    const auto H = core::rodBendingHessian(x[0], x[1], x[2], kCoefficient, false);
    const double h = 1e-6;
    for (int j = 0; j < 9; ++j) {
      Hinge p = x, q = x;
      p[j / 3][j % 3] += h;
      q[j / 3][j % 3] -= h;
      const Eigen::Matrix<double, 9, 1> fd =
          (gradient(p, kCoefficient) - gradient(q, kCoefficient)) / (2 * h);
      EXPECT_LT((H.col(j) - fd).norm(), 1e-5 * (1 + H.cwiseAbs().maxCoeff())) << "column " << j;
    }
  }
}

TEST(RodKernels, ProjectedHessianIsPositiveSemidefiniteAndExactWhereTheOriginalIs) {
  int indefinite = 0;
  for (const Hinge& x : hinges()) {
    const auto H = core::rodBendingHessian(x[0], x[1], x[2], kCoefficient, false);
    const auto P = core::rodBendingHessian(x[0], x[1], x[2], kCoefficient, true);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> eh(H), ep(P);
    EXPECT_GE(ep.eigenvalues().minCoeff(), -1e-9 * H.cwiseAbs().maxCoeff());
    if (eh.eigenvalues().minCoeff() >= -1e-12 * H.cwiseAbs().maxCoeff()) {
      EXPECT_LT((H - P).norm(), 1e-8 * (1 + H.norm()));
    } else {
      ++indefinite;
    }
  }
  EXPECT_GT(indefinite, 0);  // the bent hinges' exact Hessians are indefinite: the test bites
  // A straight rod: the exact Hessian is already semi-definite, so the projection changes nothing.
  const Hinge straight = {Vec3(0, 0, 0), Vec3(0.5, 0, 0), Vec3(1.2, 0, 0)};
  const auto H = core::rodBendingHessian(straight[0], straight[1], straight[2], 1.0, false);
  const auto P = core::rodBendingHessian(straight[0], straight[1], straight[2], 1.0, true);
  EXPECT_LT((H - P).norm(), 1e-9 * H.norm());
  EXPECT_GT(H.norm(), 0);  // and bending stiffness at rest is not zero
}

TEST(RodKernels, StraightRodAndRigidMotionsStoreNoEnergy) {
  const Hinge straight = {Vec3(0, 0, 0), Vec3(0.4, 0.2, 0.1), Vec3(1.2, 0.6, 0.3)};
  EXPECT_NEAR(energy(straight, 1.0), 0, 1e-14);
  EXPECT_LT(gradient(straight, 1.0).norm(), 1e-12);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Vec3(0.3, -0.5, 0.8).normalized()).matrix();
  for (const Hinge& x : hinges()) {
    Hinge moved;
    for (int k = 0; k < 3; ++k) moved[k] = R * x[k] + Vec3(2, -1, 0.5);
    EXPECT_NEAR(energy(moved, kCoefficient), energy(x, kCoefficient),
                1e-10 * (1 + energy(x, kCoefficient)));
    // Translations and rotations about the hinge do no work: the gradient is orthogonal to them.
    const auto g = gradient(x, kCoefficient);
    Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
    for (int k = 0; k < 3; ++k)
      force += g.segment<3>(3 * k), torque += x[k].cross(g.segment<3>(3 * k));
    EXPECT_LT(force.norm(), 1e-9 * (1 + g.norm()));
    EXPECT_LT(torque.norm(), 1e-9 * (1 + g.norm()));
  }
}

TEST(RodKernels, CurvatureOfNodesOnACircleIsOneOverItsRadius) {
  const double rho = 2.5;
  for (int n : {8, 32, 128}) {  // nodes every 2 pi / n of the circle
    const double t = 2 * std::numbers::pi / n, chord = 2 * rho * std::sin(t / 2);
    const Vec3 x0(rho * std::cos(-t), rho * std::sin(-t), 0), x1(rho, 0, 0),
        x2(rho * std::cos(t), rho * std::sin(t), 0);
    const double kappa = core::rodCurvature(x0, x1, x2, chord);
    // |kb| / l = 2 tan(t / 2) / (2 rho sin(t / 2)) = 1 / (rho cos(t / 2)): exact as t -> 0.
    EXPECT_NEAR(kappa, 1 / (rho * std::cos(t / 2)), 1e-12);
    EXPECT_GT(kappa * rho, 1.0);
    EXPECT_LT(kappa * rho - 1.0, t * t / 6);  // second order in the node spacing
  }
}

// A rod of length L bent into an arc of radius rho stores EI L / (2 rho^2) (the continuous
// energy). The discrete rod's hinges cover all but the end half-segments (a free end carries no
// moment), L - L/n, and on that length they store the continuous energy to second order.
TEST(RodNetwork, BendingEnergyOfAnArcConvergesToTheContinuousOne) {
  const double L = 2.0, rho = 1.5, EI = 0.8;
  const double exact = EI * L / (2 * rho * rho);
  double previous_error = 1;
  for (int n : {8, 16, 32, 64}) {
    core::RodParams p;
    p.length = L, p.segments = n, p.mass = 1;
    p.material = {.stretch_stiffness = 100, .bending_stiffness = EI, .radius = 0.02};
    const core::SpringNetwork rod = core::makeRod(p);
    Eigen::VectorXd X(3 * (n + 1));
    for (int i = 0; i <= n; ++i) {  // arc length preserved: no stretch energy
      const double s = L * i / n, phi = s / rho;
      X.segment<3>(3 * i) = Vec3(rho * std::sin(phi), rho * (1 - std::cos(phi)), 0);
    }
    // Chords are a little shorter than the arc: subtract the springs' share.
    double stretch = 0;
    for (const core::Spring& s : rod.springs()) {
      const double d = (X.segment<3>(3 * s.j) - X.segment<3>(3 * s.i)).norm() - s.rest_length;
      stretch += 0.5 * s.stiffness * d * d;
    }
    // Interior hinges cover L - L/n of the rod (the end half-segments carry no hinge).
    const double bending = rod.elasticEnergy(X) - stretch;
    const double error = std::abs(bending - exact * (1 - 1.0 / n)) / exact;
    EXPECT_LT(error, 0.02) << n << " segments";
    EXPECT_LT(error, previous_error / 3.5) << n << " segments";  // second order
    previous_error = error;
    EXPECT_NEAR(rod.maxRodCurvature(X), 1 / rho, 0.02 / rho);
  }
}

TEST(RodNetwork, EnergyGradientMatchesFiniteDifferences) {
  core::RodParams p;
  p.segments = 6, p.length = 1.2, p.mass = 0.5;
  p.material = {.stretch_stiffness = 50, .bending_stiffness = 0.3, .radius = 0.02};
  const core::SpringNetwork rod = core::makeRod(p);
  EXPECT_TRUE(rod.isRod());
  EXPECT_EQ(rod.numNodes(), 7);
  EXPECT_EQ(rod.numEdgeSprings(), 6);
  EXPECT_EQ(rod.rodHinges().size(), 5u);
  EXPECT_EQ(rod.faces().rows(), 0);
  EXPECT_NEAR(rod.totalMass(), 0.5, 1e-15);
  EXPECT_NEAR(rod.masses()[0], 0.5 / 12, 1e-15);  // the ends carry half a segment
  EXPECT_NEAR(rod.masses()[3], 0.5 / 6, 1e-15);
  EXPECT_NEAR(rod.springs()[0].stiffness, 50 / 0.2, 1e-12);  // EA / L
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.08, 0.08);
  Eigen::VectorXd X = rod.restPositions();
  for (int i = 0; i < X.size(); ++i) X[i] += u(rng);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(X.size());
  rod.addElasticGradient(X, g);
  const double h = 1e-6;
  for (int i = 0; i < X.size(); ++i) {
    Eigen::VectorXd a = X, b = X;
    a[i] += h, b[i] -= h;
    EXPECT_NEAR(g[i], (rod.elasticEnergy(a) - rod.elasticEnergy(b)) / (2 * h),
                1e-6 * (1 + g.norm()));
  }
}

TEST(RodNetwork, BadRodsAreRefused) {
  core::RodParams p;
  p.material = {.stretch_stiffness = 1, .bending_stiffness = 1, .radius = 0.1};
  auto bad = [&](auto change) {
    core::RodParams q = p;
    change(q);
    EXPECT_THROW(core::makeRod(q), std::invalid_argument);
  };
  bad([](core::RodParams& q) { q.segments = 1; });
  bad([](core::RodParams& q) { q.length = 0; });
  bad([](core::RodParams& q) { q.mass = -1; });
  bad([](core::RodParams& q) { q.direction = Vec3::Zero(); });
  bad([](core::RodParams& q) { q.material.bending_stiffness = 0; });
  bad([](core::RodParams& q) { q.material.stretch_stiffness = std::nan(""); });
  bad([](core::RodParams& q) { q.material.radius = 0; });
  // A bent rest polyline is refused: the hinges measure bending from straight.
  Eigen::VectorXd X = core::rodRestPositions(p);
  X[3 * 5 + 1] += 0.01;
  EXPECT_THROW(core::SpringNetwork(X, core::rodVoronoiMasses(p), p.material),
               std::invalid_argument);
  EXPECT_NO_THROW(core::makeRod(p));
}

}  // namespace
