// The St. Venant-Kirchhoff membrane triangle (core/MembraneKernels.h): gradient and Hessian
// against finite differences, invariance under rigid motion, the plane-stress moduli, and the
// patch test: a homogeneous stretch of a flat sheet gives the same stress in every triangle,
// the same energy per area and no force on any interior node, at every mesh resolution.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "core/MembraneKernels.h"

namespace {

using softpath::core::MembraneLame;
using softpath::core::MembraneRest;
using Vec3 = Eigen::Vector3d;
using Tri = std::array<Vec3, 3>;

double energy(const MembraneRest& r, const MembraneLame& m, const Tri& x) {
  return softpath::core::membraneEnergy(r, m, x[0], x[1], x[2]);
}

Eigen::Matrix<double, 9, 1> gradient(const MembraneRest& r, const MembraneLame& m, const Tri& x) {
  const auto g = softpath::core::membraneGradient(r, m, x[0], x[1], x[2]);
  Eigen::Matrix<double, 9, 1> out;
  for (int a = 0; a < 3; ++a) out.segment<3>(3 * a) = g[a];
  return out;
}

struct Sample {
  Tri rest, now;
};

// Random rest triangles, deformed by a random map with stretch and shear of up to 40 %.
std::vector<Sample> samples() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Sample> out;
  for (int s = 0; s < 20; ++s) {
    Sample k;
    for (auto& p : k.rest) p = Vec3(u(rng), u(rng), u(rng));
    Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) A(i, j) += 0.4 * u(rng);
    const Vec3 t(u(rng), u(rng), u(rng));
    for (int a = 0; a < 3; ++a) k.now[a] = A * k.rest[a] + t + Vec3(u(rng), u(rng), u(rng)) * 0.05;
    out.push_back(k);
  }
  return out;
}

const MembraneLame kMaterial = softpath::core::membraneLame(2.0e5, 0.3, 1e-3);

TEST(Membrane, GradientMatchesFiniteDifferencesOfTheEnergy) {
  for (const Sample& k : samples()) {
    const MembraneRest r = softpath::core::membraneRest(k.rest[0], k.rest[1], k.rest[2]);
    const auto g = gradient(r, kMaterial, k.now);
    const double h = 1e-6;
    for (int i = 0; i < 9; ++i) {
      Tri p = k.now, q = k.now;
      p[i / 3][i % 3] += h;
      q[i / 3][i % 3] -= h;
      const double fd = (energy(r, kMaterial, p) - energy(r, kMaterial, q)) / (2 * h);
      EXPECT_NEAR(g[i], fd, 1e-6 * (1 + g.cwiseAbs().maxCoeff())) << "component " << i;
    }
  }
}

TEST(Membrane, HessianMatchesFiniteDifferencesOfTheGradient) {
  for (const Sample& k : samples()) {
    const MembraneRest r = softpath::core::membraneRest(k.rest[0], k.rest[1], k.rest[2]);
    const auto H =
        softpath::core::membraneHessian(r, kMaterial, k.now[0], k.now[1], k.now[2], false);
    const double h = 1e-6;
    for (int j = 0; j < 9; ++j) {
      Tri p = k.now, q = k.now;
      p[j / 3][j % 3] += h;
      q[j / 3][j % 3] -= h;
      const Eigen::Matrix<double, 9, 1> fd =
          (gradient(r, kMaterial, p) - gradient(r, kMaterial, q)) / (2 * h);
      EXPECT_LT((H.col(j) - fd).norm(), 1e-6 * (1 + H.cwiseAbs().maxCoeff())) << "column " << j;
    }
  }
}

TEST(Membrane, ProjectedHessianIsPositiveSemidefiniteAndExactWhereTheOriginalIs) {
  for (const Sample& k : samples()) {
    const MembraneRest r = softpath::core::membraneRest(k.rest[0], k.rest[1], k.rest[2]);
    const auto H =
        softpath::core::membraneHessian(r, kMaterial, k.now[0], k.now[1], k.now[2], false);
    const auto P =
        softpath::core::membraneHessian(r, kMaterial, k.now[0], k.now[1], k.now[2], true);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> eh(H), ep(P);
    EXPECT_GE(ep.eigenvalues().minCoeff(), -1e-9 * H.cwiseAbs().maxCoeff());
    if (eh.eigenvalues().minCoeff() >= 0) {
      EXPECT_LT((H - P).norm(), 1e-9 * H.norm());
    }
  }
  // Compressed to half its size: the exact Hessian has negative eigenvalues, the projection none.
  const Tri rest = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  const MembraneRest r = softpath::core::membraneRest(rest[0], rest[1], rest[2]);
  const auto H = softpath::core::membraneHessian(r, kMaterial, 0.5 * rest[0], 0.5 * rest[1],
                                                 0.5 * rest[2], false);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> eh(H);
  EXPECT_LT(eh.eigenvalues().minCoeff(), 0);
}

TEST(Membrane, RestAndRigidMotionsStoreNoEnergy) {
  for (const Sample& k : samples()) {
    const MembraneRest r = softpath::core::membraneRest(k.rest[0], k.rest[1], k.rest[2]);
    EXPECT_NEAR(energy(r, kMaterial, k.rest), 0, 1e-12);
    EXPECT_LT(gradient(r, kMaterial, k.rest).norm(), 1e-9);
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(1.1, Vec3(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
    Tri moved;
    for (int a = 0; a < 3; ++a) moved[a] = R * k.rest[a] + Vec3(2, -1, 0.5);
    EXPECT_NEAR(energy(r, kMaterial, moved), 0, 1e-10);
    EXPECT_LT(gradient(r, kMaterial, moved).norm(), 1e-8);
  }
}

TEST(Membrane, SmallUniaxialStretchGivesYoungsModulusTimesThickness) {
  // Stretched by eps along x with the plane-stress lateral contraction -nu eps: the stress
  // across is zero and the stress along is Y t eps, to first order in eps.
  const double Y = 2.0e5, nu = 0.3, t = 1e-3, eps = 1e-6;
  const MembraneLame m = softpath::core::membraneLame(Y, nu, t);
  const Tri rest = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  const MembraneRest r = softpath::core::membraneRest(rest[0], rest[1], rest[2]);
  const Eigen::Matrix<double, 3, 2> F = softpath::core::membraneDeformation(
      r, rest[0], Vec3(1 + eps, 0, 0), Vec3(0, 1 - nu * eps, 0));
  const Eigen::Matrix2d S = softpath::core::membraneStress(softpath::core::greenStrain(F), m);
  EXPECT_NEAR(S(0, 0), Y * t * eps, 1e-5 * Y * t * eps);
  EXPECT_NEAR(S(1, 1), 0, 1e-5 * Y * t * eps);
  EXPECT_NEAR(S(0, 1), 0, 1e-12);
}

TEST(Membrane, PrincipalStretchesAreTheStretchesOfTheMap) {
  const Tri rest = {Vec3(0.2, 0.1, 0), Vec3(1.3, 0.3, 0), Vec3(0.4, 1.2, 0)};
  const MembraneRest r = softpath::core::membraneRest(rest[0], rest[1], rest[2]);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vec3(1, 1, 0).normalized()).toRotationMatrix();
  Tri now;
  for (int a = 0; a < 3; ++a) now[a] = R * Eigen::Vector3d(1.5, 0.8, 1).asDiagonal() * rest[a];
  const Eigen::Vector2d s = softpath::core::principalStretches(r, now[0], now[1], now[2]);
  EXPECT_NEAR(s[0], 0.8, 1e-12);
  EXPECT_NEAR(s[1], 1.5, 1e-12);
}

// The unit square as n x n cells of two triangles each, diagonals alternating, lifted into 3D
// by a rotation so that nothing relies on the sheet lying in a coordinate plane.
struct Sheet {
  std::vector<Vec3> x;
  std::vector<std::array<int, 3>> tris;
  std::vector<bool> interior;
};

Sheet sheet(int n, const Eigen::Matrix3d& R) {
  Sheet s;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      s.x.push_back(R * Vec3(double(i) / n, double(j) / n, 0));
      s.interior.push_back(i > 0 && j > 0 && i < n && j < n);
    }
  auto id = [n](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if ((i + j) % 2 == 0) {
        s.tris.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        s.tris.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      } else {
        s.tris.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
        s.tris.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    }
  return s;
}

TEST(Membrane, PatchTestHomogeneousStretchIsTheSameAtEveryResolution) {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.6, Vec3(0.2, 1, 0.4).normalized()).toRotationMatrix();
  Eigen::Matrix3d A;  // a homogeneous in-plane map of the sheet: stretch and shear
  A << 1.3, 0.2, 0, 0.1, 0.9, 0, 0, 0, 1;
  const Eigen::Matrix3d map = R * A * R.transpose();
  double reference_energy = -1;
  for (int n : {1, 2, 4, 8, 16, 32}) {
    const Sheet s = sheet(n, R);
    std::vector<Vec3> now(s.x.size());
    for (std::size_t v = 0; v < s.x.size(); ++v) now[v] = map * s.x[v];
    std::vector<Vec3> force(s.x.size(), Vec3::Zero());
    double total = 0;
    for (const auto& t : s.tris) {
      const MembraneRest r = softpath::core::membraneRest(s.x[t[0]], s.x[t[1]], s.x[t[2]]);
      total += softpath::core::membraneEnergy(r, kMaterial, now[t[0]], now[t[1]], now[t[2]]);
      const auto g =
          softpath::core::membraneGradient(r, kMaterial, now[t[0]], now[t[1]], now[t[2]]);
      for (int a = 0; a < 3; ++a) force[t[a]] -= g[a];
      // The Green strain, and so the stress, of a homogeneous map is the same in every
      // triangle; compared in the sheet's own (x, y) axes.
      const Eigen::Matrix<double, 3, 2> F =
          softpath::core::membraneDeformation(r, now[t[0]], now[t[1]], now[t[2]]);
      const Eigen::Matrix2d E = softpath::core::greenStrain(F);
      const double e_trace = E.trace(), e_norm = E.squaredNorm();
      const Eigen::Matrix2d C = A.topLeftCorner<2, 2>().transpose() * A.topLeftCorner<2, 2>();
      const Eigen::Matrix2d exact = 0.5 * (C - Eigen::Matrix2d::Identity());
      EXPECT_NEAR(e_trace, exact.trace(), 1e-12);
      EXPECT_NEAR(e_norm, exact.squaredNorm(), 1e-12);
    }
    double worst_interior = 0;
    for (std::size_t v = 0; v < now.size(); ++v)
      if (s.interior[v]) worst_interior = std::max(worst_interior, force[v].norm());
    if (reference_energy < 0) reference_energy = total;
    EXPECT_NEAR(total, reference_energy, 1e-12 * reference_energy) << n << " x " << n;
    EXPECT_LT(worst_interior, 1e-12 * kMaterial.mu) << n << " x " << n;
  }
  // The energy is the strain energy density times the area of the unit square.
  const Eigen::Matrix2d C = A.topLeftCorner<2, 2>().transpose() * A.topLeftCorner<2, 2>();
  const Eigen::Matrix2d E = 0.5 * (C - Eigen::Matrix2d::Identity());
  EXPECT_NEAR(reference_energy,
              kMaterial.mu * E.squaredNorm() + 0.5 * kMaterial.lambda * E.trace() * E.trace(),
              1e-12 * reference_energy);
}

}  // namespace
