#include "solvers/Integrator.h"

#include <algorithm>
#include <functional>
#include <stdexcept>
#include <utility>

#include "core/Error.h"
#include "core/Registry.h"

namespace softpath::solvers {

namespace {
using Factory = std::function<std::unique_ptr<Integrator>(const IntegratorOptions&)>;
const core::Registry<Factory>& registry() {
  static const core::Registry<Factory> r("simulation.integrator", "integrator",
                                         {
                                             {"explicit", makeSymplecticEuler},
                                             {"implicit_euler", makeImplicitEuler},
                                             {"cvode", makeCvode},
                                         });
  return r;
}
}  // namespace

StepStats Integrator::step(const RobotDynamics& dynamics,
                           const Eigen::Ref<const Eigen::VectorXd>& external, double h,
                           Eigen::VectorXd& X, Eigen::VectorXd& V) {
  const int n = dynamics.numDofs();
  if (X.size() != n || V.size() != n || (external.size() != 0 && external.size() != n))
    throw std::invalid_argument("Integrator::step: state sizes do not match the robot");
  if (!(h > 0)) throw std::invalid_argument("Integrator::step: h must be positive");
  StepStats s = doStep(dynamics, external, h, X, V);
  s.ok = s.ok && X.allFinite() && V.allFinite();
  return s;
}

std::unique_ptr<Integrator> Integrator::create(const std::string& name,
                                               const IntegratorOptions& options) {
  return registry().find(name)(options);
}

std::vector<std::string> Integrator::names() { return registry().names(); }

}  // namespace softpath::solvers
