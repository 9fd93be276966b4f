#pragma once
// The JSON forms of a config (result.json's "config") and of the resolved parameters. They use
// nlohmann::json, so they live here and not in ConfigLoader.h or Experiment.h: the installed
// headers need no JSON library (docs/library.md).
#include <nlohmann/json.hpp>

#include "core/Config.h"
#include "experiments/Experiment.h"

namespace softpath::experiments {

// The fully resolved config in the YAML key structure of the config file; auto values are the
// string "auto". Loading it back (JSON is valid YAML) gives the same config.
nlohmann::json configToJson(const core::ExperimentConfig& cfg);

// result.json's "resolved".
nlohmann::json resolvedToJson(const ResolvedParameters& resolved);

}  // namespace softpath::experiments
