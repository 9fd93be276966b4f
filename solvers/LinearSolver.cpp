#include "solvers/LinearSolver.h"

#include <utility>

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

std::unique_ptr<LinearSolver> LinearSolver::create(const std::string& name, const LinearSolverOptions& options) {
  if (options.cholmod != "auto" && options.cholmod != "supernodal" && options.cholmod != "simplicial")
    throw core::InputError("simulation.cholmod: unknown mode '" + options.cholmod + "' (known: auto, supernodal, simplicial)");
  if (!(options.cg_tolerance > 0 && options.cg_tolerance < 1))
    throw core::InputError("simulation.cg_tolerance: must be in (0, 1), got " + std::to_string(options.cg_tolerance));
  return registry().find(name)(options);
}

std::vector<std::string> LinearSolver::names() { return registry().names(); }

}  // namespace softpath::solvers
