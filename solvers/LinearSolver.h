#pragma once
// Extension point: solves A x = b for the symmetric positive definite systems of the implicit
// integrators (A = M + h C + h^2 K, 3N by 3N). Registered by config name
// (simulation.linear_solver) in LinearSolver.cpp: adding a solver is one file and one line.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/EnumNames.h"

namespace softpath::solvers {

struct LinearSolverOptions {
  core::CholmodMode cholmod = core::CholmodMode::kAuto;  // simulation.cholmod
  double cg_tolerance = 1e-10;  // simulation.cg_tolerance: relative residual of cg
};

struct LinearSolverCaps {
  bool reuses_symbolic = false;  // analyzePattern() once, factorize() per new matrix values
  bool direct = true;            // false for iterative solvers
};

class LinearSolver {
 public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  virtual ~LinearSolver() = default;
  virtual std::string name() const = 0;
  virtual LinearSolverCaps caps() const = 0;
  // Once per sparsity pattern. A holds both triangles.
  virtual void analyzePattern(const Matrix& A) = 0;
  // For new values of the same pattern; false if A is not positive definite (numerically).
  virtual bool factorize(const Matrix& A) = 0;
  // Uses the last factorisation; false on failure (iterative: not converged).
  virtual bool solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) = 0;
  virtual int lastIterations() const { return 0; }
  // The fill-reducing ordering of the last analyzePattern() ("amd", "metis", ...); empty for
  // solvers that factorise nothing.
  virtual std::string ordering() const { return {}; }

  static std::unique_ptr<LinearSolver> create(const std::string& name,
                                              const LinearSolverOptions& options = {});
  // throws InputError for an unknown name or option
  static std::vector<std::string> names();
};

using LinearSolverFactory =
    std::function<std::unique_ptr<LinearSolver>(const LinearSolverOptions&)>;

// Factories, one per file (CholmodSolver.cpp, EigenSolvers.cpp).
std::unique_ptr<LinearSolver> makeCholmodSolver(const LinearSolverOptions& options);
std::unique_ptr<LinearSolver> makeLdltSolver(const LinearSolverOptions& options);
std::unique_ptr<LinearSolver> makeConjugateGradientSolver(const LinearSolverOptions& options);

}  // namespace softpath::solvers
