// Eigen's own solvers: SimplicialLDLT (direct, symbolic analysis reused) and conjugate gradient
// with a Jacobi preconditioner, warm-started from the previous solution.
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>

#include "solvers/LinearSolver.h"

namespace softpath::solvers {

namespace {

class LdltSolver final : public LinearSolver {
 public:
  std::string name() const override { return "ldlt"; }
  LinearSolverCaps caps() const override { return {true, true}; }
  void analyzePattern(const Matrix& A) override { ldlt_.analyzePattern(A); }
  std::string ordering() const override { return "amd"; }  // Eigen's default for SimplicialLDLT
  bool factorize(const Matrix& A) override {
    ldlt_.factorize(A);
    return ldlt_.info() == Eigen::Success && (ldlt_.vectorD().array() > 0).all();
  }
  bool solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) override {
    x = ldlt_.solve(b);
    return ldlt_.info() == Eigen::Success && x.allFinite();
  }

 private:
  Eigen::SimplicialLDLT<Matrix, Eigen::Lower> ldlt_;
};

class ConjugateGradientSolver final : public LinearSolver {
 public:
  // A bound, not a budget: Jacobi-preconditioned CG needed 21 to 218 iterations on the step
  // matrices of robots of 162 to 10242 nodes (docs/performance.md#cg-iterations); far more means
  // the matrix is not the SPD one it should be, and the solve reports failure.
  static constexpr int kMaxIterations = 1000;

  explicit ConjugateGradientSolver(double tolerance) {
    cg_.setTolerance(tolerance);
    cg_.setMaxIterations(kMaxIterations);
  }
  std::string name() const override { return "cg"; }
  LinearSolverCaps caps() const override { return {false, false}; }
  void analyzePattern(const Matrix&) override {}
  bool factorize(const Matrix& A) override {
    cg_.compute(A);
    return cg_.info() == Eigen::Success;
  }
  bool solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) override {
    // Warm start from the previous solution of the same size (consecutive steps are alike).
    if (last_.size() != b.size()) last_ = Eigen::VectorXd::Zero(b.size());
    x = cg_.solveWithGuess(b, last_);
    last_ = x;
    iterations_ = static_cast<int>(cg_.iterations());
    return cg_.info() == Eigen::Success && x.allFinite();
  }
  int lastIterations() const override { return iterations_; }

 private:
  Eigen::ConjugateGradient<Matrix, Eigen::Lower | Eigen::Upper,
                           Eigen::DiagonalPreconditioner<double>>
      cg_;
  Eigen::VectorXd last_;
  int iterations_ = 0;
};

}  // namespace

std::unique_ptr<LinearSolver> makeLdltSolver(const LinearSolverOptions&) {
  return std::make_unique<LdltSolver>();
}
std::unique_ptr<LinearSolver> makeConjugateGradientSolver(const LinearSolverOptions& options) {
  return std::make_unique<ConjugateGradientSolver>(options.cg_tolerance);
}

}  // namespace softpath::solvers
