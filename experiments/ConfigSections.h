#pragma once
// Every section of the config file, one row each, in the order of docs/config-reference.md and
// of result.json's `config`. The loader's key tree (ConfigSchema.cpp), its parsing
// (ConfigLoader.cpp), the JSON and YAML output (ConfigOutput.cpp) and the reference's generated
// tables (ConfigReference.cpp) are all read off this list, so that a new section is a struct, a
// field table and one row in configSections() (ConfigSections.cpp).
#include <functional>
#include <string>
#include <vector>

#include "experiments/ConfigInternal.h"
#include "experiments/ConfigTableRows.h"

namespace softpath::experiments::config_detail {

struct ConfigSection {
  std::string path;  // dotted; "" is the top level
  // The block of docs/config-reference.md (`<!-- generated: NAME -->`): the path, or "top level".
  std::string reference_name;
  // The keys the section adds at `path`: a node named after the path's last component (merged
  // into one of that name already there, so that robot.shape and robot's own keys share `robot`).
  std::function<KeySpec()> keys;
  // Reads the section (and checks what it alone can check) from the file's top level; sections
  // are parsed in list order, so a check may rely on the sections above it.
  std::function<void(const Section& top, core::ExperimentConfig&)> parse;
  // The section's resolved values, placed at `path` (merged like `keys`).
  std::function<OrderedJson(const core::ExperimentConfig&)> json;
  // The rows of its generated table in docs/config-reference.md.
  std::function<std::string()> reference;
};

const std::vector<ConfigSection>& configSections();

// The Section at a path of names below the top level (none: the top level itself).
Section sectionAt(const Section& top, const std::vector<std::string>& names);

// A section that is one field table: `member` maps the config to the table's struct (a generic
// lambda, `[](auto& c) -> auto& { return c.robot.springs; }`, serves both constness), and `check`
// runs after its keys are read.
template <class S, class Member>
ConfigSection tableSection(
    const core::FieldTable<S>& (*fields)(), Member member,
    std::function<void(const Section&, core::ExperimentConfig&)> check = {}) {
  const std::string path = fields().path;
  ConfigSection s;
  s.path = path;
  s.reference_name = path;
  s.keys = [fields] { return tableSpec(fields()); };
  s.parse = [fields, member, path, check](const Section& top, core::ExperimentConfig& cfg) {
    const SectionPath split = splitSectionPath(path);
    const Section parent = sectionAt(top, split.parents);
    if (fields().required) parent.require(split.name);
    const Section here = parent.sub(split.name);
    parseFields(here, member(cfg), fields());
    if (check) check(here, cfg);
  };
  s.json = [fields, member](const core::ExperimentConfig& cfg) {
    return tableJson(member(cfg), fields());
  };
  s.reference = [fields] { return kTableHeader + tableRows(fields()); };
  return s;
}

}  // namespace softpath::experiments::config_detail
