#include "experiments/ConfigFields.h"

namespace softpath::experiments {

const core::FieldTable<core::ExperimentConfig>& topLevelFields() {
  using E = core::ExperimentConfig;
  static const core::FieldTable<E> table{
      "",
      "",
      {
          core::required(core::stringField<E>(
              "name", &E::name,
              "Experiment name; the default output folder is `out/<name>`, so only letters, "
              "digits, `_`, `.` and `-`.")),
          core::integerField<E>(
              "seed", &E::seed, 0, INT_MAX,
              "Seed of every random choice (roadmap sampling); a run is repeatable from its seed."),
      }};
  return table;
}

}  // namespace softpath::experiments
