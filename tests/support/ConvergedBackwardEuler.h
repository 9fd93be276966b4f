#pragma once
// A reference for the implicit integrators: the backward-Euler step solved to round-off, written
// apart from solvers/ImplicitEuler.cpp. The new velocity W solves
//   r(W) = h F(X + h W, W) - M (W - V) = 0,
// the minimiser of the step's incremental potential
//   Psi(W) = 1/2 |W - V|_M^2 + (h d / 2) |W|_M^2 + E(X + h W) - h F_ext . W    (r = -grad Psi).
// Damped Newton: the linear system is M + h C + h^2 (K_springs + kappa g g^T) at the iterate,
// the SPD-projected spring stiffness and the gas's rank-one term (Sherman-Morrison), which is not
// the exact Jacobian (it leaves out the springs' negative curvature and the gas's P d2V/dX2), so
// it converges linearly near the answer; the answer is r(W) = 0 whatever the matrix, and
// `residual` reports how close it got.
#include <Eigen/Core>
#include <algorithm>
#include <memory>

#include "solvers/LinearSolver.h"
#include "solvers/RobotDynamics.h"
#include "solvers/ShermanMorrison.h"

namespace softpath::test_support {

struct ConvergedStep {
  Eigen::VectorXd W;    // the new velocity; the new positions are X + h W
  double residual = 0;  // |r(W)| / |r(V)|
  int iterations = 0;
  bool ok = false;
};

inline ConvergedStep convergedBackwardEuler(const solvers::RobotDynamics& dyn,
                                            const Eigen::VectorXd& external, double h,
                                            const Eigen::VectorXd& X, const Eigen::VectorXd& V,
                                            double tolerance = 1e-12, int max_iterations = 200) {
  const Eigen::VectorXd& m = dyn.massDiagonal();
  const double d = dyn.damping();
  auto psi = [&](const Eigen::VectorXd& W) {
    const double work = external.size() == W.size() ? h * external.dot(W) : 0.0;
    return 0.5 * (W - V).cwiseAbs2().dot(m) + 0.5 * h * d * W.cwiseAbs2().dot(m) +
           dyn.potentialEnergy(X + h * W) - work;
  };
  solvers::ForceEvaluation e;
  auto residual = [&](const Eigen::VectorXd& W) {
    dyn.evaluate(X + h * W, W, external, e);
    return Eigen::VectorXd(h * e.force - m.cwiseProduct(W - V));
  };
  auto solver = solvers::LinearSolver::create("cholmod");
  solvers::SparseMatrix K;
  solvers::ImplicitStepMatrix A;
  ConvergedStep out;
  out.W = V;
  Eigen::VectorXd r = residual(out.W);
  const double r0 = std::max(r.norm(), 1e-300);
  double value = psi(out.W);
  for (out.iterations = 0; out.iterations < max_iterations && r.norm() > tolerance * r0;
       ++out.iterations) {
    dyn.assembleSpringStiffness(X + h * out.W, K);
    if (A.assemble(dyn, K, h)) solver->analyzePattern(A.matrix());
    if (!solver->factorize(A.matrix())) return out;
    Eigen::VectorXd dW, z;
    if (!solver->solve(r, dW)) return out;
    const double kappa = e.volume > 0 ? dyn.gas().volumeStiffness(e.volume) : 0.0;
    if (kappa > 0) {
      const Eigen::VectorXd g = e.volume_gradient;
      if (!solver->solve(h * h * kappa * g, z)) return out;
      solvers::applyShermanMorrison(dW, g, z);
    }
    // Backtrack on Psi; near the answer Psi's change drowns in round-off, so a step that lowers
    // the residual is accepted too.
    double t = 1;
    Eigen::VectorXd trial;
    for (int halving = 0; halving < 30; ++halving, t *= 0.5) {
      trial = out.W + t * dW;
      const double v = psi(trial);
      if (v <= value || residual(trial).norm() < r.norm()) break;
    }
    out.W = trial;
    value = psi(out.W);
    r = residual(out.W);
  }
  out.residual = r.norm() / r0;
  out.ok = out.residual <= tolerance && out.W.allFinite();
  return out;
}

}  // namespace softpath::test_support
