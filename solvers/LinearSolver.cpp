#include "solvers/LinearSolver.h"

#include <utility>

#include "core/Error.h"

namespace softpath::solvers {

namespace {
const std::vector<std::pair<std::string, LinearSolverFactory>>& registry() {
  static const std::vector<std::pair<std::string, LinearSolverFactory>> r = {
      {"cholmod", makeCholmodSolver},
      {"ldlt", makeLdltSolver},
      {"cg", makeConjugateGradientSolver},
  };
  return r;
}
}  // namespace

std::unique_ptr<LinearSolver> LinearSolver::create(const std::string& name, const LinearSolverOptions& options) {
  if (options.cholmod != "auto" && options.cholmod != "supernodal" && options.cholmod != "simplicial")
    throw core::InputError("simulation.cholmod: unknown mode '" + options.cholmod + "' (known: auto, supernodal, simplicial)");
  if (!(options.cg_tolerance > 0 && options.cg_tolerance < 1))
    throw core::InputError("simulation.cg_tolerance: must be in (0, 1), got " + std::to_string(options.cg_tolerance));
  for (const auto& [key, make] : registry())
    if (key == name) return make(options);
  std::string known;
  for (const auto& n : names()) known += (known.empty() ? "" : ", ") + n;
  throw core::InputError("simulation.linear_solver: unknown solver '" + name + "' (known: " + known + ")");
}

std::vector<std::string> LinearSolver::names() {
  std::vector<std::string> out;
  for (const auto& entry : registry()) out.push_back(entry.first);
  return out;
}

}  // namespace softpath::solvers
