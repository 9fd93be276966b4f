// Linearised backward Euler, one Newton step (Baraff and Witkin 1998):
//   (M + h C + h^2 K) dV = h (F(X, V) - h K V),  V += dV,  X += h V,
// with K = -dF/dX (Baraff and Witkin write it with dF/dX, hence their plus sign), C = damping * M,
// K = K_springs (SPD-projected per spring) + kappa g g^T, the gas term
// (kappa = nRT / V^2, g = dV/dX). The gas term is dense but rank one, so it is applied with the
// Sherman-Morrison formula: one extra solve with the sparse factorisation. Treating it
// implicitly is what keeps large steps stable with a stiff gas (PHYSICS-NOTES.md). The symbolic
// analysis of the sparse matrix is done once. The numeric factorisation is redone every step
// (refactor: every_step), or only when needed (when_needed, the default): the last factor then
// preconditions conjugate gradients on the current system, gas term included, which converges
// in a few iterations while the matrix changes slowly; when it needs more than
// kMaxReuseIterations the matrix is refactored. Either way the current system is solved to
// kReuseTolerance, so the policy changes the cost, not the answer.
#include <algorithm>

#include "solvers/Integrator.h"
#include "solvers/LinearSolver.h"

namespace softpath::solvers {

namespace {

class ImplicitEuler final : public Integrator {
 public:
  explicit ImplicitEuler(const IntegratorOptions& o)
      : solver_(LinearSolver::create(o.linear_solver, o.solver)), reuse_(o.refactor == "when_needed" && solver_->caps().direct) {}
  std::string name() const override { return "implicit_euler"; }
  IntegratorCaps caps() const override { return {true, true}; }

 protected:
  StepStats doStep(const RobotDynamics& dyn, const Eigen::Ref<const Eigen::VectorXd>& external, double h,
                   Eigen::VectorXd& X, Eigen::VectorXd& V) override {
    StepStats stats;
    dyn.evaluate(X, V, external, eval_);
    dyn.assembleSpringStiffness(X, K_);
    if (A_.assemble(dyn, K_, h)) solver_->analyzePattern(A_.matrix());
    const double h2 = h * h;

    const Eigen::VectorXd& g = eval_.volume_gradient;
    const double kappa = eval_.volume > 0 ? dyn.gas().volumeStiffness(eval_.volume) : 0.0;
    rhs_ = h * (eval_.force - h * (K_ * V + kappa * g.dot(V) * g));

    if (reuse_ && factored_ && reuseFactor(g, h2 * kappa, stats)) {
      V += dv_;
      X += h * V;
      return stats;
    }
    stats.refactored = true;
    factored_ = false;
    if (!solver_->factorize(A_.matrix()) || !solver_->solve(rhs_, dv_)) {
      stats.ok = false;
      return stats;
    }
    stats.solver_iterations = solver_->lastIterations();
    if (kappa > 0) {
      // (A + c g g^T)^-1 b = y - z (g.y) / (1 + g.z), y = A^-1 b, z = A^-1 (c g), c = h^2 kappa.
      if (!solver_->solve(h2 * kappa * g, z_)) {
        stats.ok = false;
        return stats;
      }
      stats.solver_iterations += solver_->lastIterations();
      dv_ -= z_ * (g.dot(dv_) / (1.0 + g.dot(z_)));
    }
    factored_ = true;
    V += dv_;
    X += h * V;
    return stats;
  }

 private:
  static constexpr int kMaxReuseIterations = 8;
  static constexpr double kReuseTolerance = 1e-8;

  // Preconditioned CG on (A + c g g^T) dv = rhs with the last factorisation as preconditioner.
  // Returns false (and leaves the state alone) when it does not converge quickly.
  bool reuseFactor(const Eigen::VectorXd& g, double c, StepStats& stats) {
    auto apply = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd { return A_.matrix() * x + (c * g.dot(x)) * g; };
    const double target = kReuseTolerance * rhs_.norm();
    if (!solver_->solve(rhs_, dv_)) return false;
    r_ = rhs_ - apply(dv_);
    int it = 0;
    if (r_.norm() > target) {
      if (!solver_->solve(r_, z_)) return false;
      p_ = z_;
      double rz = r_.dot(z_);
      for (it = 1; it <= kMaxReuseIterations; ++it) {
        const Eigen::VectorXd Ap = apply(p_);
        const double alpha = rz / p_.dot(Ap);
        dv_ += alpha * p_;
        r_ -= alpha * Ap;
        if (r_.norm() <= target) break;
        if (!solver_->solve(r_, z_)) return false;
        const double rz_next = r_.dot(z_);
        p_ = z_ + (rz_next / rz) * p_;
        rz = rz_next;
      }
      if (it > kMaxReuseIterations || !dv_.allFinite()) return false;
    }
    stats.solver_iterations = it;
    stats.refactored = false;
    return true;
  }

  std::unique_ptr<LinearSolver> solver_;
  bool reuse_ = false, factored_ = false;
  Eigen::VectorXd r_, p_;
  ForceEvaluation eval_;
  SparseMatrix K_;
  ImplicitStepMatrix A_;
  Eigen::VectorXd rhs_, dv_, z_;
};

}  // namespace

std::unique_ptr<Integrator> makeImplicitEuler(const IntegratorOptions& options) {
  return std::make_unique<ImplicitEuler>(options);
}

}  // namespace softpath::solvers
