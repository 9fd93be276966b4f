#pragma once
// Pure kernels of one triangle of a St. Venant-Kirchhoff membrane (a constant-strain triangle):
//   W = A0 (mu E:E + lambda/2 tr(E)^2),  E = (F^T F - I) / 2,  F = Ds Dm^-1 (3 x 2),
// with Ds = [x1 - x0, x2 - x0] and Dm the same edges of the rest triangle in its own plane.
// mu and lambda are per unit rest area (a modulus times the shell thickness: membraneLame), so
// that a triangle's stiffness follows its area and the same material gives the same stress at
// any mesh resolution, which per-edge springs do not. Kept free of any network state so that
// each kernel can be checked against finite differences (tests/core/test_membrane.cpp).
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <array>
#include <cmath>

namespace softpath::core {

// Lame parameters per unit area of a thin sheet in plane stress: Young's modulus `youngs`
// (Pa), Poisson's ratio `poisson` in [0, 0.5) and thickness (m), so mu and lambda are in N/m.
struct MembraneLame {
  double mu = 0, lambda = 0;
};
inline MembraneLame membraneLame(double youngs, double poisson, double thickness) {
  return {youngs * thickness / (2 * (1 + poisson)),
          youngs * thickness * poisson / (1 - poisson * poisson)};
}

// The rest triangle: the inverse of its edge matrix in an orthonormal basis of its plane, and
// its area. gradRows row a is d(F)/d(x_a) as a row: F changes by e_c * gradRows.row(a) when x_a
// moves along coordinate c.
struct MembraneRest {
  Eigen::Matrix2d Dm_inv = Eigen::Matrix2d::Identity();
  Eigen::Matrix<double, 3, 2> gradRows = Eigen::Matrix<double, 3, 2>::Zero();
  double area = 0;
};

inline MembraneRest membraneRest(const Eigen::Vector3d& x0, const Eigen::Vector3d& x1,
                                 const Eigen::Vector3d& x2) {
  MembraneRest r;
  const Eigen::Vector3d e1 = x1 - x0, e2 = x2 - x0, n = e1.cross(e2);
  r.area = 0.5 * n.norm();
  if (!(r.area > 0)) return r;  // degenerate: no stiffness (gradRows stay zero)
  const Eigen::Vector3d u = e1.normalized(), v = n.cross(e1).normalized();
  Eigen::Matrix2d Dm;
  Dm << u.dot(e1), u.dot(e2), v.dot(e1), v.dot(e2);
  r.Dm_inv = Dm.inverse();
  Eigen::Matrix<double, 3, 2> B;
  B << -1, -1, 1, 0, 0, 1;
  r.gradRows = B * r.Dm_inv;  // F = [x0 x1 x2] B Dm^-1
  return r;
}

inline Eigen::Matrix<double, 3, 2> membraneDeformation(const MembraneRest& r,
                                                       const Eigen::Vector3d& x0,
                                                       const Eigen::Vector3d& x1,
                                                       const Eigen::Vector3d& x2) {
  Eigen::Matrix<double, 3, 2> Ds;
  Ds.col(0) = x1 - x0;
  Ds.col(1) = x2 - x0;
  return Ds * r.Dm_inv;
}

inline Eigen::Matrix2d greenStrain(const Eigen::Matrix<double, 3, 2>& F) {
  return 0.5 * (F.transpose() * F - Eigen::Matrix2d::Identity());
}

// Second Piola-Kirchhoff stress per unit rest area (N/m): S = 2 mu E + lambda tr(E) I.
inline Eigen::Matrix2d membraneStress(const Eigen::Matrix2d& E, const MembraneLame& m) {
  return 2 * m.mu * E + m.lambda * E.trace() * Eigen::Matrix2d::Identity();
}

inline double membraneEnergy(const MembraneRest& r, const MembraneLame& m,
                             const Eigen::Vector3d& x0, const Eigen::Vector3d& x1,
                             const Eigen::Vector3d& x2) {
  const Eigen::Matrix2d E = greenStrain(membraneDeformation(r, x0, x1, x2));
  const double tr = E.trace();
  return r.area * (m.mu * E.squaredNorm() + 0.5 * m.lambda * tr * tr);
}

// dW/dx_a for a = 0, 1, 2: A0 P g_a with P = F S (first Piola-Kirchhoff) and g_a =
// gradRows.row(a)^T.
inline std::array<Eigen::Vector3d, 3> membraneGradient(const MembraneRest& r, const MembraneLame& m,
                                                       const Eigen::Vector3d& x0,
                                                       const Eigen::Vector3d& x1,
                                                       const Eigen::Vector3d& x2) {
  const Eigen::Matrix<double, 3, 2> F = membraneDeformation(r, x0, x1, x2);
  const Eigen::Matrix<double, 3, 2> P = F * membraneStress(greenStrain(F), m);
  std::array<Eigen::Vector3d, 3> g;
  for (int a = 0; a < 3; ++a) g[a] = r.area * P * r.gradRows.row(a).transpose();
  return g;
}

// d^2W/dx^2 (9 x 9, vertex-major: x0, x1, x2), exact: moving x_b along c changes F by
// dF = e_c g_b^T, so dP = dF S + F dS with dS = 2 mu dE + lambda tr(dE) I and
// dE = (dF^T F + F^T dF) / 2. With projectSpd, negative eigenvalues (compression) are clamped
// at zero so that the assembled stiffness stays positive semi-definite for the implicit solve.
inline Eigen::Matrix<double, 9, 9> membraneHessian(const MembraneRest& r, const MembraneLame& m,
                                                   const Eigen::Vector3d& x0,
                                                   const Eigen::Vector3d& x1,
                                                   const Eigen::Vector3d& x2, bool projectSpd) {
  const Eigen::Matrix<double, 3, 2> F = membraneDeformation(r, x0, x1, x2);
  const Eigen::Matrix2d S = membraneStress(greenStrain(F), m);
  Eigen::Matrix<double, 9, 9> H;
  for (int b = 0; b < 3; ++b)
    for (int c = 0; c < 3; ++c) {
      Eigen::Matrix<double, 3, 2> dF = Eigen::Matrix<double, 3, 2>::Zero();
      dF.row(c) = r.gradRows.row(b);
      const Eigen::Matrix2d dE = 0.5 * (dF.transpose() * F + F.transpose() * dF);
      const Eigen::Matrix2d dS =
          2 * m.mu * dE + m.lambda * dE.trace() * Eigen::Matrix2d::Identity();
      const Eigen::Matrix<double, 3, 2> dP = dF * S + F * dS;
      for (int a = 0; a < 3; ++a)
        H.block<3, 1>(3 * a, 3 * b + c) = r.area * dP * r.gradRows.row(a).transpose();
    }
  H = 0.5 * (H + H.transpose());  // exact up to rounding; symmetric for the eigen-solver
  if (!projectSpd) return H;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> eig(H);
  const Eigen::Matrix<double, 9, 1> clamped = eig.eigenvalues().cwiseMax(0.0);
  return eig.eigenvectors() * clamped.asDiagonal() * eig.eigenvectors().transpose();
}

// The principal stretches of the triangle (singular values of F, smaller first): a strain
// measure of the element, independent of how its edges happen to be oriented.
inline Eigen::Vector2d principalStretches(const MembraneRest& r, const Eigen::Vector3d& x0,
                                          const Eigen::Vector3d& x1, const Eigen::Vector3d& x2) {
  const Eigen::Matrix<double, 3, 2> F = membraneDeformation(r, x0, x1, x2);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(F.transpose() * F);
  return eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
}

}  // namespace softpath::core
