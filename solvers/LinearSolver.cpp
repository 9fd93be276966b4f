#include "solvers/LinearSolver.h"

#include <algorithm>
#include <utility>

#include "core/ConfigFields.h"
#include "core/Error.h"
#include "core/Registry.h"

namespace softpath::solvers {

namespace {
const core::Registry<LinearSolverFactory>& registry() {
  static const core::Registry<LinearSolverFactory> r("simulation.linear_solver", "solver",
                                                     {
                                                         {"cholmod", makeCholmodSolver},
                                                         {"ldlt", makeLdltSolver},
                                                         {"cg", makeConjugateGradientSolver},
                                                     });
  return r;
}
}  // namespace

std::unique_ptr<LinearSolver> LinearSolver::create(const std::string& name,
                                                   const LinearSolverOptions& options) {
  // The simulation table's bound (planning/ConfigFields.cpp), for options built by hand.
  core::checkNumber("simulation.cg_tolerance", options.cg_tolerance, core::Bound::OpenUnit);
  return registry().find(name)(options);
}

std::vector<std::string> LinearSolver::names() { return registry().names(); }

}  // namespace softpath::solvers
