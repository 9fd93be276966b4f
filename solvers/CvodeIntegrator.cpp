// CVODE (SUNDIALS 6.4): variable-order, variable-step BDF with Newton iteration on the
// first-order system y = (x, v) (FirstOrderSystem.h). The Newton systems go either through a
// matrix-free SUNLinearSolver of our own that reduces them to the 3N SPD system (cholmod, ldlt,
// cg) or through SUNDIALS' sparse matrix and KLU (klu, without the dense gas term). A call whose
// state the contact resolver changed restarts CVODE; an untouched one goes on from where CVODE
// stands, with no stop time. Why each of these choices, with the measurements behind them:
// docs/performance.md#the-cvode-integrator. No exception leaves a C callback: each one catches,
// stores the exception and reports an unrecoverable failure; doStep rethrows it once CVode has
// returned.
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <exception>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "core/ConfigFields.h"
#include "core/Error.h"
#include "solvers/FirstOrderSystem.h"
#include "solvers/Integrator.h"

namespace softpath::solvers {

namespace {

// CVODE's default limit, set explicitly: a planner step that needs more internal steps has gone
// wrong.
constexpr long kMaxInternalSteps = 500;

struct FreeContext {
  void operator()(SUNContext c) const { SUNContext_Free(&c); }
};
struct FreeVector {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct FreeMatrix {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};
struct FreeLinearSolver {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
struct FreeCvode {
  void operator()(void* mem) const { CVodeFree(&mem); }
};
using ContextPtr = std::unique_ptr<std::remove_pointer_t<SUNContext>, FreeContext>;
using VectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, FreeVector>;
using MatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, FreeMatrix>;
using LinearSolverPtr = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, FreeLinearSolver>;
using CvodePtr = std::unique_ptr<void, FreeCvode>;

void check(int flag, const char* what) {
  if (flag < 0)
    throw std::runtime_error(std::string("CVODE: ") + what + " failed (flag " +
                             std::to_string(flag) + ")");
}

// Failures reach the caller as StepStats::ok = false; CVODE's messages would only clutter the
// terminal of a planner that expects some steps to fail.
void silentErrors(int, const char*, const char*, char*, void*) {}

class CvodeIntegrator final : public Integrator {
 public:
  explicit CvodeIntegrator(const IntegratorOptions& o)
      : linear_solver_(o.linear_solver),
        solver_options_(o.solver),
        klu_(o.linear_solver == "klu"),
        rtol_(o.rtol),
        atol_(o.atol) {
    // The simulation table's bounds (planning/ConfigFields.cpp), for options built by hand; atol
    // arrives resolved, never auto.
    core::checkNumber("simulation.rtol", rtol_, core::Bound::OpenUnit);
    core::checkNumber("simulation.atol", atol_, core::Bound::Positive);
    if (!klu_)
      newton_ = std::make_unique<ReducedNewtonSolver>(linear_solver_,
                                                      solver_options_);  // unknown names fail here
  }
  // SUNDIALS holds pointers to this object (user data, the linear solver's content).
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;
  std::string name() const override { return "cvode"; }
  IntegratorCaps caps() const override { return {true, true}; }

 protected:
  StepStats doStep(const RobotDynamics& dyn, const Eigen::Ref<const Eigen::VectorXd>& external,
                   double h, Eigen::VectorXd& X, Eigen::VectorXd& V) override {
    if (!system_ || &system_->dynamics() != &dyn || system_->size() != 2 * dyn.numDofs())
      build(dyn, X, V);
    void* mem = cvode_.get();
    const int n = dyn.numDofs();
    double* y = N_VGetArrayPointer(y_.get());
    // Nothing changed the state since the last step (no contact, no volume correction): CVODE
    // goes on with its order, step size and Newton matrix instead of restarting. Only the
    // external force is new, held constant over the step like every force here.
    const bool resume = resumable_ && h == tolerance_h_ &&
                        Eigen::Map<const Eigen::VectorXd>(y, n) == X &&
                        Eigen::Map<const Eigen::VectorXd>(y + n, n) == V;
    resumable_ = false;
    if (h != tolerance_h_) {
      double* a = N_VGetArrayPointer(abstol_.get());
      std::fill(a, a + n, atol_);
      std::fill(a + n, a + 2 * n, atol_ / h);
      check(CVodeSVtolerances(mem, rtol_, abstol_.get()), "CVodeSVtolerances");
      // An internal step spans at most one planner step (docs/performance.md#the-cvode-integrator).
      check(CVodeSetMaxStep(mem, h), "CVodeSetMaxStep");
      tolerance_h_ = h;
    }
    system_->setExternal(external);
    if (resume) {
      t_ += h;
    } else {
      Eigen::Map<Eigen::VectorXd>(y, n) = X;
      Eigen::Map<Eigen::VectorXd>(y + n, n) = V;
      check(CVodeReInit(mem, 0.0, y_.get()), "CVodeReInit");
      t_ = h;
      counted_iterations_ = counted_setups_ = 0;  // CVodeReInit resets CVODE's counters
    }
    sunrealtype t = 0;
    const int flag = CVode(mem, t_, y_.get(), &t, CV_NORMAL);
    if (pending_) std::rethrow_exception(std::exchange(pending_, nullptr));
    StepStats stats;
    if (flag < 0) {
      stats.ok = false;  // X and V are left at the start of the step
      return stats;
    }
    long iterations = 0, setups = 0;
    CVodeGetNumNonlinSolvIters(mem, &iterations);
    CVodeGetNumLinSolvSetups(mem, &setups);
    stats.solver_iterations =
        static_cast<int>(iterations - counted_iterations_);  // = linear solves
    stats.refactored = setups > counted_setups_;
    counted_iterations_ = iterations;
    counted_setups_ = setups;
    resumable_ = true;
    X = Eigen::Map<const Eigen::VectorXd>(y, n);
    V = Eigen::Map<const Eigen::VectorXd>(y + n, n);
    return stats;
  }

 private:
  // Everything that depends on the robot: the vectors, CVODE's memory, the linear solver, and
  // the symbolic analyses (once per robot).
  void build(const RobotDynamics& dyn, const Eigen::VectorXd& X, const Eigen::VectorXd& V) {
    try {
      buildFor(dyn, X, V);
    } catch (...) {
      system_.reset();  // the next step starts over
      throw;
    }
  }

  void buildFor(const RobotDynamics& dyn, const Eigen::VectorXd& X, const Eigen::VectorXd& V) {
    cvode_.reset();
    ls_.reset();
    jacobian_.reset();
    abstol_.reset();
    y_.reset();
    context_.reset();
    if (!klu_)
      newton_ = std::make_unique<ReducedNewtonSolver>(
          linear_solver_, solver_options_);  // a fresh symbolic analysis
    system_ = std::make_unique<FirstOrderSystem>(dyn);
    tolerance_h_ = std::numeric_limits<double>::quiet_NaN();
    resumable_ = false;
    const int n = dyn.numDofs(), size = 2 * n;

    SUNContext context = nullptr;
    check(SUNContext_Create(nullptr, &context), "SUNContext_Create");
    context_.reset(context);
    y_.reset(N_VNew_Serial(size, context));
    abstol_.reset(N_VNew_Serial(size, context));
    if (!y_ || !abstol_) throw std::bad_alloc();
    double* y = N_VGetArrayPointer(y_.get());
    Eigen::Map<Eigen::VectorXd>(y, n) = X;
    Eigen::Map<Eigen::VectorXd>(y + n, n) = V;

    cvode_.reset(CVodeCreate(CV_BDF, context));
    if (!cvode_) throw std::bad_alloc();
    void* mem = cvode_.get();
    check(CVodeInit(mem, &CvodeIntegrator::rhsFn, 0.0, y_.get()), "CVodeInit");
    // Before the linear solver: CVODE passes the user data it holds then to the setup callback.
    check(CVodeSetUserData(mem, this), "CVodeSetUserData");
    check(CVodeSetErrHandlerFn(mem, silentErrors, nullptr), "CVodeSetErrHandlerFn");
    check(CVodeSetMaxNumSteps(mem, kMaxInternalSteps), "CVodeSetMaxNumSteps");
    if (klu_) {
      system_->linearize(y);
      const SparseMatrix& J = system_->sparseJacobian();
      jacobian_outer_.assign(J.outerIndexPtr(), J.outerIndexPtr() + size + 1);
      jacobian_inner_.assign(J.innerIndexPtr(), J.innerIndexPtr() + J.nonZeros());
      jacobian_.reset(SUNSparseMatrix(size, size, J.nonZeros(), CSC_MAT, context));
      ls_.reset(SUNLinSol_KLU(y_.get(), jacobian_.get(), context));
      if (!jacobian_ || !ls_) throw std::bad_alloc();
      // SUNLinSol_KLU's initialize, which CVODE runs after every CVodeReInit, discards the
      // symbolic analysis; without it the analysis is done once and later setups only refactor
      // (KLU still refactorises afresh when its condition estimate deteriorates).
      ls_->ops->initialize = nullptr;
      check(CVodeSetLinearSolver(mem, ls_.get(), jacobian_.get()), "CVodeSetLinearSolver");
      check(CVodeSetJacFn(mem, &CvodeIntegrator::jacobianFn), "CVodeSetJacFn");
    } else {
      ls_.reset(makeReducedSolver(context));
      check(CVodeSetLinearSolver(mem, ls_.get(), nullptr), "CVodeSetLinearSolver");
      check(CVodeSetPreconditioner(mem, &CvodeIntegrator::setupFn, nullptr),
            "CVodeSetPreconditioner");
    }
  }

  // Runs a callback body; an exception is kept for doStep and reported to SUNDIALS as `failure`.
  template <class F>
  int guarded(int failure, F&& body) noexcept {
    try {
      return body();
    } catch (...) {
      pending_ = std::current_exception();
      return failure;
    }
  }

  static int rhsFn(sunrealtype, N_Vector y, N_Vector ydot, void* self) {
    auto* me = static_cast<CvodeIntegrator*>(self);
    return me->guarded(-1, [&] {
      // Non-finite forces are recoverable: CVODE retries with a smaller step.
      return me->system_->rhs(N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)) ? 0 : 1;
    });
  }

  // klu route: J = df/dy into CVODE's sparse matrix (CVODE zeroes its structure before each call).
  static int jacobianFn(sunrealtype, N_Vector y, N_Vector, SUNMatrix Jac, void* self, N_Vector,
                        N_Vector, N_Vector) {
    auto* me = static_cast<CvodeIntegrator*>(self);
    return me->guarded(-1, [&] {
      me->system_->linearize(N_VGetArrayPointer(y));
      const SparseMatrix& J = me->system_->sparseJacobian();
      if (SUNSparseMatrix_NNZ(Jac) < J.nonZeros()) return -1;
      std::copy(me->jacobian_outer_.begin(), me->jacobian_outer_.end(),
                SUNSparseMatrix_IndexPointers(Jac));
      std::copy(me->jacobian_inner_.begin(), me->jacobian_inner_.end(),
                SUNSparseMatrix_IndexValues(Jac));
      std::copy(J.valuePtr(), J.valuePtr() + J.nonZeros(), SUNSparseMatrix_Data(Jac));
      return Eigen::Map<const Eigen::VectorXd>(J.valuePtr(), J.nonZeros()).allFinite() ? 0 : 1;
    });
  }

  // cholmod route, CVODE's preconditioner-setup callback: re-linearise unless CVODE says the
  // last linearisation is still good, then factorise for this gamma.
  static int setupFn(sunrealtype, N_Vector y, N_Vector, sunbooleantype jok, sunbooleantype* jcur,
                     sunrealtype gamma, void* self) {
    auto* me = static_cast<CvodeIntegrator*>(self);
    return me->guarded(-1, [&] {
      *jcur = !jok;
      if (!jok) me->system_->linearize(N_VGetArrayPointer(y));
      return me->newton_->factorize(*me->system_, gamma) ? 0 : 1;
    });
  }

  // ---- the matrix-free linear solver of the cholmod route (SUNDIALS' generic ops table)
  struct ReducedSolverContent {
    CvodeIntegrator* owner = nullptr;
    void* setup_data = nullptr;  // CVODE's memory, for its preconditioner-setup wrapper
    SUNPSetupFn setup = nullptr;
  };

  SUNLinearSolver makeReducedSolver(SUNContext context) {
    SUNLinearSolver s = SUNLinSolNewEmpty(context);
    if (!s) throw std::bad_alloc();
    reduced_content_ = {this, nullptr, nullptr};
    s->content = &reduced_content_;  // owned by the integrator, outlives the solver
    s->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_ITERATIVE; };
    s->ops->getid = [](SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; };
    // Required of a matrix-free solver; the solve is direct, so products with I - gamma J are
    // never needed.
    s->ops->setatimes = [](SUNLinearSolver, void*, SUNATimesFn) { return int{SUNLS_SUCCESS}; };
    s->ops->setpreconditioner = [](SUNLinearSolver s, void* data, SUNPSetupFn setup, SUNPSolveFn) {
      auto* c = static_cast<ReducedSolverContent*>(s->content);
      c->setup_data = data;
      c->setup = setup;
      return int{SUNLS_SUCCESS};
    };
    s->ops->setup = [](SUNLinearSolver s, SUNMatrix) {
      auto* c = static_cast<ReducedSolverContent*>(s->content);
      if (!c->setup) return int{SUNLS_PSET_FAIL_UNREC};
      const int r = c->setup(c->setup_data);
      return r == 0  ? int{SUNLS_SUCCESS}
             : r > 0 ? int{SUNLS_PSET_FAIL_REC}
                     : int{SUNLS_PSET_FAIL_UNREC};
    };
    s->ops->solve = [](SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) {
      CvodeIntegrator* me = static_cast<ReducedSolverContent*>(s->content)->owner;
      return me->guarded(SUNLS_PACKAGE_FAIL_UNREC, [&] {
        return me->newton_->solve(*me->system_, N_VGetArrayPointer(b), N_VGetArrayPointer(x))
                   ? int{SUNLS_SUCCESS}
                   : int{SUNLS_PACKAGE_FAIL_REC};
      });
    };
    s->ops->free = [](SUNLinearSolver s) {
      if (!s) return int{SUNLS_SUCCESS};
      s->content = nullptr;
      SUNLinSolFreeEmpty(s);
      return int{SUNLS_SUCCESS};
    };
    return s;
  }

  std::string linear_solver_;
  LinearSolverOptions solver_options_;
  bool klu_;
  double rtol_, atol_;
  double tolerance_h_ =
      std::numeric_limits<double>::quiet_NaN();  // h the abstol vector was set for
  double t_ = 0;            // CVODE's time at the end of the current planner step
  bool resumable_ = false;  // y_ holds the state the last step returned
  long counted_iterations_ = 0, counted_setups_ = 0;  // CVODE's counters at the last step's end
  std::unique_ptr<FirstOrderSystem> system_;
  std::unique_ptr<ReducedNewtonSolver> newton_;
  ReducedSolverContent reduced_content_;
  std::vector<sunindextype> jacobian_outer_, jacobian_inner_;
  std::exception_ptr pending_;
  // Declared in the order of creation: destroyed CVODE first, the context last.
  ContextPtr context_;
  VectorPtr y_, abstol_;
  MatrixPtr jacobian_;
  LinearSolverPtr ls_;
  CvodePtr cvode_;
};

}  // namespace

std::unique_ptr<Integrator> makeCvode(const IntegratorOptions& options) {
  return std::make_unique<CvodeIntegrator>(options);
}

}  // namespace softpath::solvers
