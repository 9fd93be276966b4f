#pragma once
// The robot of a prepared experiment (experiments/Experiment.h): a closed robot's spring network
// (or membrane) and gas from its rest surface, or an open rod (robot.shape.rod) with no gas, and
// the refusals of the settings that do not apply to it.
#include "experiments/Experiment.h"

namespace softpath::experiments {

// Sets e.robot and e.gas from e.config and e.scene, and the resolved radius, edge_stiffness,
// nRT and stretch_modulus. Throws core::InputError naming the key.
void buildRobot(PreparedExperiment& e);

}  // namespace softpath::experiments
