#pragma once
// Extension point: how the hard volume-preservation constraint is kept
// (docs/design.md#volume-preservation-two-ways). Applied after the dynamic step and contact
// resolution of every path-query step; registered by config name (volume.method) in
// VolumeMethod.cpp.
//  - local_pressure (the paper): the gas pressure is part of the dynamics and the local limits
//    (strain, pressure change) are checked by the path query; this method changes nothing.
//  - global_nlopt: projects the step's positions onto |V(X) - V0| <= eps V0 by a constrained
//    minimisation (solvers/GlobalVolumeProjection.cpp).
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "core/Config.h"
#include "solvers/ContactResolver.h"
#include "solvers/RobotDynamics.h"

namespace softpath::solvers {

struct VolumeStepResult {
  bool ok = true;       // false: the constraint could not be met (the link is pruned)
  int iterations = 0;   // optimiser iterations (0 for local methods)
  std::string message;  // why it failed, for prune_reasons
};

class VolumeMethod {
 public:
  virtual ~VolumeMethod() = default;
  virtual std::string name() const = 0;
  // X_prev: positions at the start of the step; X, V: after integration and contact resolution,
  // corrected in place (V consistently with X); contacts: the resolver's contacts of this step.
  virtual VolumeStepResult apply(const RobotDynamics& dynamics,
                                 const std::vector<NodeContact>& contacts, double h,
                                 const Eigen::VectorXd& X_prev, Eigen::VectorXd& X,
                                 Eigen::VectorXd& V) = 0;

  static std::unique_ptr<VolumeMethod> create(
      const core::VolumeConfig& config);  // throws InputError
  static std::vector<std::string> names();
};

std::unique_ptr<VolumeMethod> makeLocalPressure(const core::VolumeConfig& config);
// volume.algorithm, xtol_rel and max_iterations configure NLopt (throws InputError on bad values).
std::unique_ptr<VolumeMethod> makeGlobalNlopt(const core::VolumeConfig& config);
// The values of volume.algorithm: the NLopt algorithms global_nlopt drives.
std::vector<std::string> globalNloptAlgorithms();

}  // namespace softpath::solvers
