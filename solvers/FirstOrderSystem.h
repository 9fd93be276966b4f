#pragma once
// The robot's equations of motion M a = F(X, V) + F_ext as the first-order system that the CVODE
// integrator hands to SUNDIALS (CvodeIntegrator.cpp), kept free of SUNDIALS types so that tests
// can check it directly:
//   y = (x, v) (6N),  y' = f(y) = (v, M^-1 (F(x, v) + F_ext)),  F_ext constant over a step,
//   J = df/dy = [[0, I], [-M^-1 K, -M^-1 C]],  C = damping * M,
//   K = -dF/dx = K_springs + kappa g g^T,  kappa = nRT / V^2,  g = dV/dx.
// K is the stiffness of ImplicitEuler: spring blocks SPD-projected and the gas's indefinite
// -P d2V/dx2 term dropped. Both only approximate J (the Newton iteration converges to the exact
// residual regardless) and keep the reduced Newton matrix below symmetric positive definite.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "solvers/LinearSolver.h"
#include "solvers/RobotDynamics.h"

namespace softpath::solvers {

class FirstOrderSystem {
 public:
  explicit FirstOrderSystem(const RobotDynamics& dynamics);

  const RobotDynamics& dynamics() const { return dyn_; }
  int size() const { return 2 * n_; }
  // External force for the coming step: empty (none) or 3N.
  void setExternal(const Eigen::Ref<const Eigen::VectorXd>& external) { external_ = external; }

  // ydot = f(y), both of size(); false when the forces are not finite.
  bool rhs(const double* y, double* ydot);

  // Evaluates K_springs, g and kappa at y for everything below.
  void linearize(const double* y);
  const SparseMatrix& springStiffness() const { return K_; }
  const Eigen::VectorXd& volumeGradient() const { return g_; }
  double gasStiffness() const { return kappa_; }

  // J without the dense gas term, 6N x 6N compressed columns; the pattern is fixed per robot and
  // stores the whole diagonal (explicit zeros in the x block), so I - gamma J keeps it.
  const SparseMatrix& sparseJacobian();
  // J d with the gas term: the Jacobian ReducedNewtonSolver inverts.
  Eigen::VectorXd applyJacobian(const Eigen::VectorXd& d) const;

 private:
  const RobotDynamics& dyn_;
  int n_;
  Eigen::VectorXd external_;
  ForceEvaluation eval_, lin_eval_;
  SparseMatrix K_, J_;
  Eigen::VectorXd g_;
  double kappa_ = 0;
};

// Solves CVODE's Newton systems (I - gamma J) z = r on the 6N system through the 3N SPD system.
// Written out, with r = (r_x, r_v), z = (z_x, z_v):
//   z_x - gamma z_v = r_x
//   z_v + gamma M^-1 K z_x + gamma M^-1 C z_v = r_v
// Substituting z_x = r_x + gamma z_v and multiplying the second row by M:
//   (M + gamma C + gamma^2 K) z_v = M r_v - gamma K r_x,   z_x = r_x + gamma z_v.
// With K = K_springs + kappa g g^T the matrix is A + c g g^T, A = M + gamma C + gamma^2 K_springs
// sparse SPD and c = gamma^2 kappa; as in ImplicitEuler the rank-one term is applied with
// Sherman-Morrison (ShermanMorrison.h), w = A^-1 (c g) computed once per factorisation. The
// symbolic analysis of A is done once.
class ReducedNewtonSolver {
 public:
  // Any LinearSolver name (cholmod, ldlt, cg); throws core::InputError for an unknown one.
  explicit ReducedNewtonSolver(const std::string& linear_solver,
                               const LinearSolverOptions& options = {});

  // Factorises for the last linearize() of `system` and gamma; false if that fails (the matrix
  // is not numerically positive definite, or not finite).
  bool factorize(const FirstOrderSystem& system, double gamma);
  // z = (I - gamma J)^-1 r with the gamma and linearisation of the last factorize(); r and z
  // have system.size() entries and may be the same array.
  bool solve(const FirstOrderSystem& system, const double* r, double* z);
  double gamma() const { return gamma_; }

 private:
  std::unique_ptr<LinearSolver> solver_;
  ImplicitStepMatrix A_;
  double gamma_ = 0;
  bool gas_ = false;
  Eigen::VectorXd w_, b_, y_;
};

}  // namespace softpath::solvers
