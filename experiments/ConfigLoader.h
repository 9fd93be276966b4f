#pragma once
// Experiment config files (docs/config-reference.md): YAML -> core::ExperimentConfig,
// every key validated, and back to JSON/YAML with every default spelled out, so that a run can be
// repeated from the config stored in its result.json.
#include <optional>
#include <string>
#include <vector>

#include "core/Config.h"

namespace softpath::experiments {

// Reads and validates a config file. `overrides` are `--set` strings `key.path=value` (the value
// is parsed as YAML, e.g. `robot.start=[0,0,5]`; list items are addressed as `obstacles[1].scale`)
// applied to the YAML tree before validation. base_dir is the config file's folder (absolute);
// mesh paths are resolved against it, checked for existence and stored absolute.
// Throws core::InputError with one message naming the file, the key and, where known, the line.
core::ExperimentConfig loadConfig(const std::string& path,
                                  const std::vector<std::string>& overrides = {});

// Same as loadConfig, from text: source_name is used in messages, base_dir resolves mesh paths
// (made absolute against the working directory if relative).
core::ExperimentConfig parseConfig(const std::string& yaml_text, const std::string& source_name,
                                   const std::string& base_dir,
                                   const std::vector<std::string>& overrides = {});

// The resolved config as a YAML document (configToJson in experiments/JsonForms.h), keys in the
// order of the config reference.
std::string configToYaml(const core::ExperimentConfig& cfg);

// Every dotted key path, sections included, in reference order. Keys of list items are written
// with `[]`: `obstacles[].sphere.radius`.
std::vector<std::string> knownKeys();

// The candidate closest to `word` by edit distance (case-insensitive, adjacent swaps count one),
// if it is close enough to be a plausible typo: the "did you mean" of every input message.
std::optional<std::string> didYouMean(const std::string& word,
                                      const std::vector<std::string>& candidates);

}  // namespace softpath::experiments
