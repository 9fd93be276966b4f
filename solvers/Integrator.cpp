#include "solvers/Integrator.h"

#include <functional>
#include <stdexcept>
#include <utility>

#include "core/Error.h"

namespace softpath::solvers {

namespace {
using Factory = std::function<std::unique_ptr<Integrator>(const IntegratorOptions&)>;
const std::vector<std::pair<std::string, Factory>>& registry() {
  static const std::vector<std::pair<std::string, Factory>> r = {
      {"explicit", makeSymplecticEuler},
      {"implicit_euler", makeImplicitEuler},
      {"cvode", makeCvode},
  };
  return r;
}
}  // namespace

StepStats Integrator::step(const RobotDynamics& dynamics, const Eigen::Ref<const Eigen::VectorXd>& external,
                           double h, Eigen::VectorXd& X, Eigen::VectorXd& V) {
  const int n = dynamics.numDofs();
  if (X.size() != n || V.size() != n || (external.size() != 0 && external.size() != n))
    throw std::invalid_argument("Integrator::step: state sizes do not match the robot");
  if (!(h > 0)) throw std::invalid_argument("Integrator::step: h must be positive");
  StepStats s = doStep(dynamics, external, h, X, V);
  s.ok = s.ok && X.allFinite() && V.allFinite();
  return s;
}

std::unique_ptr<Integrator> Integrator::create(const std::string& name, const IntegratorOptions& options) {
  if (options.refactor != "every_step" && options.refactor != "when_needed")
    throw core::InputError("simulation.refactor: unknown policy '" + options.refactor + "' (known: every_step, when_needed)");
  for (const auto& [key, make] : registry())
    if (key == name) return make(options);
  std::string known;
  for (const auto& n : names()) known += (known.empty() ? "" : ", ") + n;
  throw core::InputError("simulation.integrator: unknown integrator '" + name + "' (known: " + known + ")");
}

std::vector<std::string> Integrator::names() {
  std::vector<std::string> out;
  for (const auto& entry : registry()) out.push_back(entry.first);
  return out;
}

}  // namespace softpath::solvers
