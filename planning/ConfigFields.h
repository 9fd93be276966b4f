#pragma once
// The key tables of the config sections planning owns (core/ConfigFields.h): workspace (the box
// the roadmap samples), roadmap, simulation (the path query's loop, with the integrator and
// linear solver it drives).
#include "core/ConfigFields.h"

namespace softpath::planning {

const core::FieldTable<core::WorkspaceConfig>& workspaceFields();
const core::FieldTable<core::RoadmapConfig>& roadmapFields();
const core::FieldTable<core::SimulationConfig>& simulationFields();

}  // namespace softpath::planning
