#include "core/MaterialPresets.h"

namespace softpath::core {

const Registry<MaterialValues>& materialPresets() {
  // Moduli of rubbers depend on the strain they are measured at: the silicones' are the
  // datasheets' secant moduli at 100 % strain, the rubbers' small-strain values
  // (docs/materials.md).
  static const Registry<MaterialValues> presets{"robot.material.preset",
                                                "material preset",
                                                {
                                                    {"ecoflex_00_30", {69e3, 0.49, 1070.0, 1e-3}},
                                                    {"dragon_skin_10", {152e3, 0.49, 1070.0, 1e-3}},
                                                    {"latex", {1.2e6, 0.49, 930.0, 0.15e-3}},
                                                    {"nitrile", {3.0e6, 0.49, 1000.0, 0.08e-3}},
                                                    {"balloon", {1.2e6, 0.49, 930.0, 0.25e-3}},
                                                }};
  return presets;
}

std::vector<std::string> materialPresetChoices() {
  std::vector<std::string> names{"none"};
  for (const std::string& n : materialPresets().names()) names.push_back(n);
  return names;
}

void applyMaterialPreset(const std::string& name, MaterialConfig& m) {
  if (name == "none") return;
  const MaterialValues& v = materialPresets().find(name);
  m.preset = name;
  m.model = MaterialModel::kMembrane;
  m.youngs_modulus = v.youngs_modulus;
  m.poisson = v.poisson;
  m.density = v.density;
  m.thickness = v.thickness;
}

}  // namespace softpath::core
