// CHOLMOD (SuiteSparse) Cholesky: symbolic analysis once per pattern, numeric factorisation per
// new values. BLAS and OpenMP are pinned to one thread: on small systems and shared cores their
// default thread pools made factorisations 4 to 7 times slower
// (docs/performance.md#threads).
#include <cholmod.h>

#include <stdexcept>

#include "solvers/LinearSolver.h"
#include "solvers/ThreadPinning.h"

namespace softpath::solvers {

namespace {

class CholmodSolver final : public LinearSolver {
 public:
  explicit CholmodSolver(core::CholmodMode mode) {
    pinLoadedLibraryThreads();
    cholmod_start(&common_);
    common_.print = 0;
    common_.error_handler = nullptr;  // failures are reported through return values
    // LL^T also in simplicial mode: its LDL^T would accept an indefinite matrix without a word.
    common_.final_ll = 1;
    // auto lets CHOLMOD choose by the flops per non-zero of the factor (supernodal for all but
    // the smallest robots here); the others force one method, for ablations.
    common_.supernodal = mode == core::CholmodMode::kSupernodal   ? CHOLMOD_SUPERNODAL
                         : mode == core::CholmodMode::kSimplicial ? CHOLMOD_SIMPLICIAL
                                                                  : CHOLMOD_AUTO;
    // Try AMD and METIS and keep the ordering with the smaller factor. CHOLMOD's default
    // (nmethods = 0) tries METIS only when AMD's flops per factor entry reach 500; on the robots'
    // surface meshes they stay below (429 at 10242 nodes), so it kept AMD, whose factor there has
    // 4.2e6 entries and 1.8e9 flops against METIS's 3.3e6 and 0.9e9. The analysis is done once
    // per robot, the factorisation every step: the extra METIS call is paid back in one step.
    common_.nmethods = 2;
    common_.method[0].ordering = CHOLMOD_AMD;
    common_.method[1].ordering = CHOLMOD_METIS;
    common_.postorder = 1;
  }
  ~CholmodSolver() override {
    if (factor_) cholmod_free_factor(&factor_, &common_);
    if (Y_) cholmod_free_dense(&Y_, &common_);
    if (E_) cholmod_free_dense(&E_, &common_);
    if (X_) cholmod_free_dense(&X_, &common_);
    cholmod_finish(&common_);
  }
  CholmodSolver(const CholmodSolver&) = delete;
  CholmodSolver& operator=(const CholmodSolver&) = delete;

  std::string name() const override { return "cholmod"; }
  std::string ordering() const override {
    switch (ordering_) {
      case CHOLMOD_NATURAL:
        return "natural";
      case CHOLMOD_GIVEN:
        return "given";
      case CHOLMOD_AMD:
        return "amd";
      case CHOLMOD_METIS:
        return "metis";
      case CHOLMOD_NESDIS:
        return "nesdis";
      case CHOLMOD_COLAMD:
        return "colamd";
      default:
        return {};
    }
  }
  LinearSolverCaps caps() const override { return {true, true}; }

  void analyzePattern(const Matrix& A) override {
    if (factor_) cholmod_free_factor(&factor_, &common_);
    cholmod_sparse view = wrap(A);
    factor_ = cholmod_analyze(&view, &common_);
    if (!factor_) throw std::runtime_error("CHOLMOD: symbolic analysis failed");
    ordering_ = common_.method[common_.selected].ordering;
  }

  bool factorize(const Matrix& A) override {
    if (!factor_) analyzePattern(A);
    cholmod_sparse view = wrap(A);
    const int ok = cholmod_factorize(&view, factor_, &common_);
    return ok && common_.status == CHOLMOD_OK && factor_->minor == factor_->n;
  }

  bool solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) override {
    if (!factor_) return false;
    cholmod_dense B;
    B.nrow = b.size();
    B.ncol = 1;
    B.nzmax = b.size();
    B.d = b.size();
    B.x = const_cast<double*>(b.data());
    B.z = nullptr;
    B.xtype = CHOLMOD_REAL;
    B.dtype = CHOLMOD_DOUBLE;
    // solve2 keeps its workspace (Y_, E_) and result (X_) across calls: no allocation per step.
    if (!cholmod_solve2(CHOLMOD_A, factor_, &B, nullptr, &X_, nullptr, &Y_, &E_, &common_))
      return false;
    x = Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(X_->x), b.size());
    return x.allFinite();
  }

 private:
  // A view of Eigen's compressed column storage (both triangles are stored; CHOLMOD reads one).
  static cholmod_sparse wrap(const Matrix& A) {
    if (!A.isCompressed()) throw std::logic_error("CHOLMOD needs a compressed matrix");
    cholmod_sparse s{};
    s.nrow = A.rows();
    s.ncol = A.cols();
    s.nzmax = A.nonZeros();
    s.p = const_cast<int*>(A.outerIndexPtr());
    s.i = const_cast<int*>(A.innerIndexPtr());
    s.x = const_cast<double*>(A.valuePtr());
    s.stype = 1;  // upper triangle: CHOLMOD factorises it without transposing
    s.itype = CHOLMOD_INT;
    s.xtype = CHOLMOD_REAL;
    s.dtype = CHOLMOD_DOUBLE;
    s.sorted = 1;
    s.packed = 1;
    return s;
  }

  cholmod_common common_{};
  cholmod_factor* factor_ = nullptr;
  int ordering_ = -1;
  cholmod_dense *X_ = nullptr, *Y_ = nullptr, *E_ = nullptr;
};

}  // namespace

std::unique_ptr<LinearSolver> makeCholmodSolver(const LinearSolverOptions& options) {
  return std::make_unique<CholmodSolver>(options.cholmod);
}

}  // namespace softpath::solvers
