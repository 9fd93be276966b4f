// Linearised backward Euler, one Newton step (Baraff and Witkin 1998):
//   (M + h C + h^2 K) dV = h (F(X, V) - h K V),  V += dV,  X += h V,
// K = K_springs (SPD-projected per spring) + kappa g g^T, the gas term applied by
// Sherman-Morrison (rank one: one extra solve). The gas is implicit because explicit pressure
// made large steps blow up with a stiff gas. refactor: every_step refactorises each step;
// when_needed (the default) reuses the last factor as the CG preconditioner until CG needs more
// than kMaxReuseIterations; never solves the nonlinear step with one constant Laplacian matrix
// (Liu et al. 2013) by conjugated chord iterations. Friction contacts (RobotDynamics::setFriction)
// enter the linearised step as the damping h S(V) of their secant, with the force at V; `never`
// does not take them (caps().friction). The derivation and the accuracy measured for
// each policy: docs/performance.md#the-implicit-euler-step.
#include <algorithm>

#include "core/Error.h"

#include "solvers/CgProgress.h"
#include "solvers/Integrator.h"
#include "solvers/LinearSolver.h"
#include "solvers/ShermanMorrison.h"

namespace softpath::solvers {

namespace {

class ImplicitEuler final : public Integrator {
 public:
  explicit ImplicitEuler(const IntegratorOptions& o)
      : solver_(LinearSolver::create(o.linear_solver, o.solver)),
        reuse_(o.refactor == core::RefactorPolicy::kWhenNeeded && solver_->caps().direct),
        constant_(o.refactor == core::RefactorPolicy::kNever) {
    if (constant_ && !solver_->caps().direct)
      throw core::InputError(
          "simulation.refactor: 'never' needs a direct solver (cholmod or ldlt): it factorises one "
          "constant matrix; '" +
          o.linear_solver + "' factorises nothing");
  }
  std::string name() const override { return "implicit_euler"; }
  // refactor: never's constant matrix cannot take the friction's damping.
  IntegratorCaps caps() const override { return {true, true, !constant_, !constant_}; }

 protected:
  StepStats doStep(const RobotDynamics& dyn, const Eigen::Ref<const Eigen::VectorXd>& external,
                   double h, Eigen::VectorXd& X, Eigen::VectorXd& V) override {
    if (constant_) return chordStep(dyn, external, h, X, V);
    StepStats stats;
    dyn.evaluate(X, V, external, eval_);
    dyn.assembleSpringStiffness(X, K_);
    if (A_.assemble(dyn, K_, h)) solver_->analyzePattern(A_.matrix());
    // Friction, linearised by its secant at V: eval_.force holds -S(V) V, the matrix h S(V).
    A_.addFrictionDamping(dyn, V, h);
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
      // (A + c g g^T)^-1 b by Sherman-Morrison, c = h^2 kappa.
      if (!solver_->solve(h2 * kappa * g, z_)) {
        stats.ok = false;
        return stats;
      }
      stats.solver_iterations += solver_->lastIterations();
      applyShermanMorrison(dv_, g, z_);
    }
    factored_ = true;
    V += dv_;
    X += h * V;
    return stats;
  }

 private:
  static constexpr int kMaxReuseIterations = 8;
  static constexpr double kReuseTolerance = 1e-8;
  static constexpr double kHopelessMargin = 100;
  static constexpr int kMaxChordIterations = 20;
  static constexpr double kChordTolerance = 1e-5;
  static constexpr int kMaxHalvings = 4;

  // refactor: never. Factorises (M + h C + h^2 L) once per robot and h (N x N).
  bool prepareConstant(const RobotDynamics& dyn, double h) {
    const int n = dyn.network().numNodes();
    if (constant_ready_ && constant_for_ == &dyn && constant_h_ == h && An_.rows() == n)
      return true;
    constant_ready_ = false;
    An_ = (h * h) * dyn.springLaplacian();
    const double diag_scale = 1.0 + h * dyn.damping();
    for (int i = 0; i < n; ++i) An_.coeffRef(i, i) += diag_scale * dyn.network().masses()[i];
    An_.makeCompressed();
    solver_->analyzePattern(An_);
    if (!solver_->factorize(An_)) return false;
    constant_for_ = &dyn;
    constant_h_ = h;
    constant_ready_ = true;
    return true;
  }

  // x = (A_c (x) I_3)^-1 b, one N x N solve per axis.
  bool solveAxes(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
    const Eigen::Index n = b.size() / 3;
    x.resize(b.size());
    for (int c = 0; c < 3; ++c) {
      axis_b_ = Eigen::Map<const Eigen::VectorXd, 0, Eigen::InnerStride<3>>(b.data() + c, n);
      if (!solver_->solve(axis_b_, axis_x_)) return false;
      Eigen::Map<Eigen::VectorXd, 0, Eigen::InnerStride<3>>(x.data() + c, n) = axis_x_;
    }
    return true;
  }

  // The step's incremental potential as a function of the new velocity W (backward Euler is its
  // minimiser: its gradient is -r, r the residual below):
  //   Psi(W) = (1 + h d)/2 |W - V / (1 + h d)|_M^2 + E(X + h W) - h F_ext . W,  d = damping.
  double incrementalPotential(const RobotDynamics& dyn,
                              const Eigen::Ref<const Eigen::VectorXd>& external, double h,
                              const Eigen::VectorXd& X, const Eigen::VectorXd& V,
                              const Eigen::VectorXd& W) {
    const double s = 1.0 + h * dyn.damping();
    const double kinetic = 0.5 * s * (W - V / s).cwiseAbs2().dot(dyn.massDiagonal());
    const double work = external.size() == W.size() ? h * external.dot(W) : 0.0;
    return kinetic + dyn.potentialEnergy(X + h * W) - work;
  }

  StepStats chordStep(const RobotDynamics& dyn, const Eigen::Ref<const Eigen::VectorXd>& external,
                      double h, Eigen::VectorXd& X, Eigen::VectorXd& V) {
    StepStats stats;
    if (!constant_ready_ || constant_for_ != &dyn || constant_h_ != h) {
      stats.refactored = true;
      if (!prepareConstant(dyn, h)) {
        stats.ok = false;
        return stats;
      }
    }
    const Eigen::VectorXd& m = dyn.massDiagonal();
    // Start from the better of W = V (inertia) and W = 0 (at rest) by Psi; every iterate keeps
    // Psi at or below it. Psi(W) <= Psi(0) is what makes backward Euler dissipate:
    // it gives KE(W) + E(X + h W) <= KE(V) + E(X) - (h d / 2) |W|_M^2 without external forces.
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(V.size());
    const double psi_moving = incrementalPotential(dyn, external, h, X, V, V);
    const double psi_rest = incrementalPotential(dyn, external, h, X, V, zero);
    v_next_ = psi_moving <= psi_rest ? V : zero;
    double psi = std::min(psi_moving, psi_rest);
    dyn.evaluate(X + h * v_next_, v_next_, external, eval_);
    rhs_ = h * eval_.force - m.cwiseProduct(v_next_ - V);
    // The gas's rank-one term at the starting point, for the whole step.
    const double c = eval_.volume > 0 ? h * h * dyn.gas().volumeStiffness(eval_.volume) : 0.0;
    double gz = 0;
    if (c > 0) {
      gas_g_ = eval_.volume_gradient;
      if (!solveAxes(c * gas_g_, z_)) {
        stats.ok = false;
        return stats;
      }
      gz = gas_g_.dot(z_);
    }
    int it = 0;
    bool have_direction = false;
    double rz_previous = 0;
    while (it < kMaxChordIterations) {
      ++it;
      // The chord step: the constant matrix applied to the exact residual.
      if (!solveAxes(rhs_, pz_)) {
        stats.ok = false;
        return stats;
      }
      if (c > 0) applyShermanMorrison(pz_, gas_g_, z_, gz);
      if (!pz_.allFinite()) {
        stats.ok = false;
        return stats;
      }
      // Polak-Ribiere (PR+) conjugation of the chord steps: preconditioned nonlinear CG on Psi,
      // the constant factor as preconditioner. The step length along the direction comes from
      // the secant of the residual between its two ends (one more force evaluation): plain
      // chord steps of length 1 barely move the modes the constant matrix over-stiffens.
      double beta = 0;
      if (have_direction) beta = std::max(0.0, pz_.dot(rhs_ - rhs_previous_) / rz_previous);
      if (beta > 0) {
        direction_ = pz_ + beta * direction_;
        if (!(direction_.dot(rhs_) > 0))
          direction_ = pz_, beta = 0;  // not a descent direction: restart
      } else {
        direction_ = pz_;
      }
      rz_previous = pz_.dot(rhs_);
      rhs_previous_ = rhs_;
      trial_ = v_next_ + direction_;
      dyn.evaluate(X + h * trial_, trial_, external, eval_);
      const double curvature =
          direction_.dot(rhs_ - (h * eval_.force - m.cwiseProduct(trial_ - V)));
      const double alpha = curvature > 0 ? direction_.dot(rhs_) / curvature : 1.0;
      delta_ = alpha * direction_;
      // Where the constant matrix bounds the stiffness the chord step decreases Psi; the gas's
      // curvature is not bounded by it, so halve the step until Psi does not grow (after a
      // restart from the plain chord step), and stop where halving does not help.
      bool accepted = false;
      for (int halving = 0; halving <= kMaxHalvings && !accepted; ++halving) {
        trial_ = v_next_ + delta_;
        const double psi_trial = incrementalPotential(dyn, external, h, X, V, trial_);
        if (psi_trial <= psi) {
          accepted = true;
          psi = psi_trial;
          v_next_ = trial_;
        } else if (halving == 0 && (beta > 0 || alpha != 1)) {
          delta_ = pz_;  // the conjugate step overshot: fall back to the chord step
          direction_ = pz_;
        } else {
          delta_ *= 0.5;
        }
      }
      if (!accepted) break;
      have_direction = true;
      if (delta_.norm() <= kChordTolerance * v_next_.norm() || it == kMaxChordIterations) break;
      dyn.evaluate(X + h * v_next_, v_next_, external, eval_);
      rhs_ = h * eval_.force - m.cwiseProduct(v_next_ - V);
    }
    stats.solver_iterations = it;
    V = v_next_;
    X += h * V;
    return stats;
  }

  // Preconditioned CG on (A + c g g^T) dv = rhs with the last factorisation as preconditioner.
  // Returns false (and leaves the state alone) when it does not converge quickly.
  bool reuseFactor(const Eigen::VectorXd& g, double c, StepStats& stats) {
    auto apply = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
      return A_.matrix() * x + (c * g.dot(x)) * g;
    };
    const double target = kReuseTolerance * rhs_.norm();
    if (!solver_->solve(rhs_, dv_)) return false;
    r_ = rhs_ - apply(dv_);
    int it = 0;
    if (r_.norm() > target) {
      const double first = r_.norm();
      if (!solver_->solve(r_, z_)) return false;
      p_ = z_;
      double rz = r_.dot(z_);
      for (it = 1; it <= kMaxReuseIterations; ++it) {
        const Eigen::VectorXd Ap = apply(p_);
        const double alpha = rz / p_.dot(Ap);
        dv_ += alpha * p_;
        r_ -= alpha * Ap;
        if (r_.norm() <= target) break;
        // Hopeless attempts stop early: each iteration costs a solve, an eighth of a
        // factorisation at 10242 nodes (docs/performance.md#step-cost-at-each-size-in-ball-in-cup).
        if (cgCannotReach(first, r_.norm(), target, it, kMaxReuseIterations, kHopelessMargin))
          return false;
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
  bool constant_ = false, constant_ready_ = false;
  const RobotDynamics* constant_for_ = nullptr;
  double constant_h_ = 0;
  SparseMatrix An_;
  Eigen::VectorXd axis_b_, axis_x_, delta_, v_next_, trial_, gas_g_, pz_, direction_, rhs_previous_;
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
