#include "solvers/VolumeMethod.h"

#include <functional>
#include <utility>

#include "core/Error.h"

namespace softpath::solvers {

namespace {

class LocalPressure final : public VolumeMethod {
 public:
  std::string name() const override { return "local_pressure"; }
  VolumeStepResult apply(const RobotDynamics&, const std::vector<NodeContact>&, double, const Eigen::VectorXd&,
                         Eigen::VectorXd&, Eigen::VectorXd&) override {
    return {};
  }
};

using Factory = std::function<std::unique_ptr<VolumeMethod>(const core::VolumeConfig&)>;
const std::vector<std::pair<std::string, Factory>>& registry() {
  static const std::vector<std::pair<std::string, Factory>> r = {
      {"local_pressure", makeLocalPressure},
      {"global_nlopt", makeGlobalNlopt},
  };
  return r;
}

}  // namespace

std::unique_ptr<VolumeMethod> makeLocalPressure(const core::VolumeConfig&) { return std::make_unique<LocalPressure>(); }

std::unique_ptr<VolumeMethod> VolumeMethod::create(const core::VolumeConfig& config) {
  for (const auto& [key, make] : registry())
    if (key == config.method) return make(config);
  std::string known;
  for (const auto& n : names()) known += (known.empty() ? "" : ", ") + n;
  throw core::InputError("volume.method: unknown method '" + config.method + "' (known: " + known + ")");
}

std::vector<std::string> VolumeMethod::names() {
  std::vector<std::string> out;
  for (const auto& entry : registry()) out.push_back(entry.first);
  return out;
}

}  // namespace softpath::solvers
