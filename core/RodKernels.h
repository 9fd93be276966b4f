#pragma once
// Pure kernels of an open rod's bending at one interior node x1 between its edges
// e0 = x1 - x0 and e1 = x2 - x1: the discrete elastic rod's curvature binormal (Bergou et al.,
// "Discrete Elastic Rods", 2008) of a rod that is straight at rest,
//   kb = 2 e0 x e1 / (|e0| |e1| + e0 . e1),   |kb| = 2 tan(phi / 2),
// phi the turning angle at the node, and the bending energy
//   E = EI / (2 l) |kb|^2 = EI / (2 l) * 4 (1 - c) / (1 + c),   c = cos phi,
// with l the node's Voronoi length (half of each adjacent rest edge). |kb| / l is the pointwise
// curvature, so E is the node's share of the continuous EI/2 integral of kappa^2 ds and a finer
// rod of the same EI is the same rod. Twist is not modelled: a round rod with a straight rest
// shape and no torque at its ends stays untwisted, which decouples twist from bending. The
// stretching of each edge is a plain spring (core/SpringKernels.h) of stiffness EA / L.
// Kept free of any network state so that each kernel can be checked against finite differences
// (tests/core/test_rod.cpp).
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>

namespace softpath::core {

// cos phi and its derivatives with respect to the two edges. P_k = I - u_k u_k^T.
struct RodHingeAngle {
  double c = 1;
  Eigen::Vector3d dc_de0 = Eigen::Vector3d::Zero(), dc_de1 = Eigen::Vector3d::Zero();
  Eigen::Vector3d u0 = Eigen::Vector3d::Zero(), u1 = Eigen::Vector3d::Zero();
  double l0 = 0, l1 = 0;
  bool valid = false;  // false for an edge of zero length (no direction, no bending measure)
};

inline RodHingeAngle rodHingeAngle(const Eigen::Vector3d& x0, const Eigen::Vector3d& x1,
                                   const Eigen::Vector3d& x2) {
  RodHingeAngle a;
  const Eigen::Vector3d e0 = x1 - x0, e1 = x2 - x1;
  a.l0 = e0.norm(), a.l1 = e1.norm();
  if (!(a.l0 > 0) || !(a.l1 > 0)) return a;
  a.u0 = e0 / a.l0, a.u1 = e1 / a.l1;
  a.c = a.u0.dot(a.u1);
  a.dc_de0 = (a.u1 - a.c * a.u0) / a.l0;
  a.dc_de1 = (a.u0 - a.c * a.u1) / a.l1;
  a.valid = true;
  return a;
}

// |kb|^2 = 4 (1 - c) / (1 + c) and its first two derivatives in c. Folded back on itself
// (c = -1) the curvature is infinite; callers keep c above -1 (the bend limit stops far short).
inline double rodKb2(double c) { return 4 * (1 - c) / (1 + c); }
inline double rodKb2Prime(double c) { return -8 / ((1 + c) * (1 + c)); }
inline double rodKb2Second(double c) { return 16 / ((1 + c) * (1 + c) * (1 + c)); }

// The pointwise curvature |kb| / l at the node [1/length]; times the rod's radius it is the
// bending strain of its surface fibres, the measure of the bend limit.
inline double rodCurvature(const Eigen::Vector3d& x0, const Eigen::Vector3d& x1,
                           const Eigen::Vector3d& x2, double voronoi_length) {
  const RodHingeAngle a = rodHingeAngle(x0, x1, x2);
  if (!a.valid) return 0;
  return std::sqrt(std::max(0.0, rodKb2(a.c))) / voronoi_length;
}

// E = EI / (2 l) |kb|^2; `coefficient` is EI / (2 l).
inline double rodBendingEnergy(const Eigen::Vector3d& x0, const Eigen::Vector3d& x1,
                               const Eigen::Vector3d& x2, double coefficient) {
  const RodHingeAngle a = rodHingeAngle(x0, x1, x2);
  return a.valid ? coefficient * rodKb2(a.c) : 0.0;
}

// dE/dx_k for k = 0, 1, 2: with G0 = dE/de0 and G1 = dE/de1, (-G0, G0 - G1, G1).
inline std::array<Eigen::Vector3d, 3> rodBendingGradient(const Eigen::Vector3d& x0,
                                                         const Eigen::Vector3d& x1,
                                                         const Eigen::Vector3d& x2,
                                                         double coefficient) {
  const RodHingeAngle a = rodHingeAngle(x0, x1, x2);
  if (!a.valid) return {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  const double f = coefficient * rodKb2Prime(a.c);
  const Eigen::Vector3d G0 = f * a.dc_de0, G1 = f * a.dc_de1;
  return {-G0, G0 - G1, G1};
}

// d^2E/dx^2 (9 x 9, node-major: x0, x1, x2), exact, from the 6 x 6 Hessian in the edges
//   H_e = a [f'' dc dc^T + f' d^2c],
//   d^2c/de0^2 = -(u0 g0^T + g0 u0^T) / l0 - c P0 / l0^2   (g0 = dc/de0; likewise for e1),
//   d^2c/de0 de1 = P0 P1 / (l0 l1),
// mapped by e0 = x1 - x0, e1 = x2 - x1. With projectSpd the negative eigenvalues of H_e are
// clamped at zero before the map, which keeps the assembled stiffness positive semi-definite for
// the implicit solve (a 6 x 6 eigen-decomposition per node).
inline Eigen::Matrix<double, 9, 9> rodBendingHessian(const Eigen::Vector3d& x0,
                                                     const Eigen::Vector3d& x1,
                                                     const Eigen::Vector3d& x2, double coefficient,
                                                     bool projectSpd) {
  Eigen::Matrix<double, 9, 9> H = Eigen::Matrix<double, 9, 9>::Zero();
  const RodHingeAngle a = rodHingeAngle(x0, x1, x2);
  if (!a.valid) return H;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d P0 = I - a.u0 * a.u0.transpose(), P1 = I - a.u1 * a.u1.transpose();
  const Eigen::Vector3d &g0 = a.dc_de0, &g1 = a.dc_de1;
  Eigen::Matrix<double, 6, 1> dc;
  dc << g0, g1;
  Eigen::Matrix<double, 6, 6> d2c;
  d2c.block<3, 3>(0, 0) =
      -(a.u0 * g0.transpose() + g0 * a.u0.transpose()) / a.l0 - a.c * P0 / (a.l0 * a.l0);
  d2c.block<3, 3>(3, 3) =
      -(a.u1 * g1.transpose() + g1 * a.u1.transpose()) / a.l1 - a.c * P1 / (a.l1 * a.l1);
  d2c.block<3, 3>(0, 3) = P0 * P1 / (a.l0 * a.l1);
  d2c.block<3, 3>(3, 0) = d2c.block<3, 3>(0, 3).transpose();
  Eigen::Matrix<double, 6, 6> He =
      coefficient * (rodKb2Second(a.c) * dc * dc.transpose() + rodKb2Prime(a.c) * d2c);
  He = 0.5 * (He + He.transpose());
  if (projectSpd) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(He);
    const Eigen::Matrix<double, 6, 1> clamped = eig.eigenvalues().cwiseMax(0.0);
    He = eig.eigenvectors() * clamped.asDiagonal() * eig.eigenvectors().transpose();
  }
  // J = [[-I, I, 0], [0, -I, I]]: H = J^T He J, block (p, q) = sum_ij J(i, p) J(j, q) He(i, j).
  constexpr double J[2][3] = {{-1, 1, 0}, {0, -1, 1}};
  for (int p = 0; p < 3; ++p)
    for (int q = 0; q < 3; ++q)
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) {
          const double w = J[i][p] * J[j][q];
          if (w != 0) H.block<3, 3>(3 * p, 3 * q) += w * He.block<3, 3>(3 * i, 3 * j);
        }
  return H;
}

}  // namespace softpath::core
