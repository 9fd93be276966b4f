#include "solvers/VolumeMethod.h"

#include <functional>
#include <utility>

#include "core/Error.h"
#include "core/Registry.h"

namespace softpath::solvers {

namespace {

class LocalPressure final : public VolumeMethod {
 public:
  std::string name() const override { return "local_pressure"; }
  VolumeStepResult apply(const RobotDynamics&, const std::vector<NodeContact>&, double,
                         const Eigen::VectorXd&, Eigen::VectorXd&, Eigen::VectorXd&) override {
    return {};
  }
};

using Factory = std::function<std::unique_ptr<VolumeMethod>(const core::VolumeConfig&)>;
const core::Registry<Factory>& registry() {
  static const core::Registry<Factory> r("volume.method", "method",
                                         {
                                             {"local_pressure", makeLocalPressure},
                                             {"global_nlopt", makeGlobalNlopt},
                                         });
  return r;
}

}  // namespace

std::unique_ptr<VolumeMethod> makeLocalPressure(const core::VolumeConfig&) {
  return std::make_unique<LocalPressure>();
}

std::unique_ptr<VolumeMethod> VolumeMethod::create(const core::VolumeConfig& config) {
  return registry().find(config.method)(config);
}

std::vector<std::string> VolumeMethod::names() { return registry().names(); }

}  // namespace softpath::solvers
