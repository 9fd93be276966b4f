#include "solvers/FirstOrderSystem.h"

#include <algorithm>
#include <stdexcept>

#include "solvers/ShermanMorrison.h"

namespace softpath::solvers {

FirstOrderSystem::FirstOrderSystem(const RobotDynamics& dynamics)
    : dyn_(dynamics), n_(dynamics.numDofs()) {}

bool FirstOrderSystem::rhs(const double* y, double* ydot) {
  const Eigen::Map<const Eigen::VectorXd> x(y, n_), v(y + n_, n_);
  dyn_.evaluate(x, v, external_, eval_);
  Eigen::Map<Eigen::VectorXd>(ydot, n_) = v;
  Eigen::Map<Eigen::VectorXd>(ydot + n_, n_) = eval_.force.cwiseQuotient(dyn_.massDiagonal());
  return eval_.force.allFinite();
}

void FirstOrderSystem::linearize(const double* y) {
  const Eigen::Map<const Eigen::VectorXd> x(y, n_), v(y + n_, n_);
  dyn_.evaluate(x, v, Eigen::VectorXd(), lin_eval_);
  dyn_.assembleSpringStiffness(x, K_);
  g_ = lin_eval_.volume_gradient;
  kappa_ = lin_eval_.volume > 0 ? dyn_.gas().volumeStiffness(lin_eval_.volume) : 0.0;
}

const SparseMatrix& FirstOrderSystem::sparseJacobian() {
  if (K_.rows() != n_)
    throw std::logic_error("FirstOrderSystem: sparseJacobian() before linearize()");
  const int* Ko = K_.outerIndexPtr();
  const int* Ki = K_.innerIndexPtr();
  if (J_.rows() != 2 * n_) {
    // Column j < n: the x-block diagonal (zero), then -M^-1 K below it; column n + j: the
    // identity above and the damping diagonal. Rows come out sorted because K's are.
    J_.resize(2 * n_, 2 * n_);
    J_.resizeNonZeros(K_.nonZeros() + 3 * n_);
    int* Jo = J_.outerIndexPtr();
    int* Ji = J_.innerIndexPtr();
    int p = 0;
    for (int j = 0; j < n_; ++j) {
      Jo[j] = p;
      Ji[p++] = j;
      for (int k = Ko[j]; k < Ko[j + 1]; ++k) Ji[p++] = n_ + Ki[k];
    }
    for (int j = 0; j < n_; ++j) {
      Jo[n_ + j] = p;
      Ji[p++] = j;
      Ji[p++] = n_ + j;
    }
    Jo[2 * n_] = p;
  }
  const Eigen::VectorXd& m = dyn_.massDiagonal();
  const double* Kv = K_.valuePtr();
  const int* Jo = J_.outerIndexPtr();
  double* Jv = J_.valuePtr();
  for (int j = 0; j < n_; ++j) {
    int p = Jo[j];
    Jv[p++] = 0.0;
    for (int k = Ko[j]; k < Ko[j + 1]; ++k) Jv[p++] = -Kv[k] / m[Ki[k]];
  }
  for (int j = 0; j < n_; ++j) {
    Jv[Jo[n_ + j]] = 1.0;
    Jv[Jo[n_ + j] + 1] = -dyn_.damping();
  }
  return J_;
}

Eigen::VectorXd FirstOrderSystem::applyJacobian(const Eigen::VectorXd& d) const {
  const auto dx = d.head(n_), dv = d.tail(n_);
  Eigen::VectorXd out(2 * n_);
  out.head(n_) = dv;
  out.tail(n_) = -(K_ * dx + (kappa_ * g_.dot(dx)) * g_).cwiseQuotient(dyn_.massDiagonal()) -
                 dyn_.damping() * dv;
  return out;
}

ReducedNewtonSolver::ReducedNewtonSolver(const std::string& linear_solver,
                                         const LinearSolverOptions& options)
    : solver_(LinearSolver::create(linear_solver, options)) {}

bool ReducedNewtonSolver::factorize(const FirstOrderSystem& system, double gamma) {
  const SparseMatrix& K = system.springStiffness();
  if (A_.assemble(system.dynamics(), K, gamma)) solver_->analyzePattern(A_.matrix());
  gamma_ = gamma;
  // A state gone non-finite fails here, the same way for every linear solver.
  const SparseMatrix& A = A_.matrix();
  if (!Eigen::Map<const Eigen::VectorXd>(A.valuePtr(), A.nonZeros()).allFinite() ||
      !solver_->factorize(A))
    return false;
  const double c = gamma * gamma * system.gasStiffness();
  gas_ = c > 0;
  if (gas_ && !solver_->solve(c * system.volumeGradient(), w_)) return false;
  return true;
}

bool ReducedNewtonSolver::solve(const FirstOrderSystem& system, const double* r, double* z) {
  const SparseMatrix& K = system.springStiffness();
  const int n = static_cast<int>(K.rows());
  const Eigen::Map<const Eigen::VectorXd> rx(r, n), rv(r + n, n);
  const Eigen::VectorXd& g = system.volumeGradient();
  const RobotDynamics& dyn = system.dynamics();
  b_ = dyn.massDiagonal().cwiseProduct(rv) -
       gamma_ * (K * rx + (system.gasStiffness() * g.dot(rx)) * g);
  if (!solver_->solve(b_, y_)) return false;
  if (gas_) applyShermanMorrison(y_, g, w_);
  // r_x is read before z_x is written, element by element, so r and z may alias.
  Eigen::Map<Eigen::VectorXd> zx(z, n), zv(z + n, n);
  zx = rx + gamma_ * y_;
  zv = y_;
  return y_.allFinite();
}

}  // namespace softpath::solvers
