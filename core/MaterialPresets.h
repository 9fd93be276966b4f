#pragma once
// Measured skin materials for robot.material.preset, in SI units (Pa, kg/m^3, m); their sources
// are in docs/materials.md. A preset fills a MaterialConfig before the config's own keys are
// read, so that a key given next to the preset overrides its value.
#include <string>
#include <vector>

#include "core/Config.h"
#include "core/Registry.h"

namespace softpath::core {

struct MaterialValues {
  double youngs_modulus;  // [Pa]
  double poisson;
  double density;    // [kg/m^3]
  double thickness;  // [m], a typical wall of the part it is made into
};

// The presets by name, in the order of docs/materials.md's table.
const Registry<MaterialValues>& materialPresets();

// "none" followed by the presets' names: the choices of robot.material.preset.
std::vector<std::string> materialPresetChoices();

// Puts preset `name`'s values into `m` and selects the membrane model; "none" leaves `m` alone.
// An unknown name throws InputError naming robot.material.preset and the known names.
void applyMaterialPreset(const std::string& name, MaterialConfig& m);

}  // namespace softpath::core
