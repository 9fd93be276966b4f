// The resolved config as ordered JSON (result.json's `config`) and as YAML, every default spelled
// out, in the key order of the config reference.
#include <algorithm>

#include "experiments/ConfigAlternatives.h"
#include "experiments/ConfigFields.h"
#include "experiments/ConfigInternal.h"
#include "experiments/JsonForms.h"
#include "planning/ConfigFields.h"
#include "solvers/ConfigFields.h"

namespace softpath::experiments {
namespace config_detail {
OrderedJson toOrderedJson(const core::ExperimentConfig& c) {
  OrderedJson j = tableJson(c, topLevelFields());
  j["workspace"] = tableJson(c.workspace, planning::workspaceFields());
  j["obstacles"] = OrderedJson::array();
  for (const auto& o : c.obstacles)
    j["obstacles"].push_back(alternativeJson(obstacleAlternatives(), o));
  const auto& r = c.robot;
  OrderedJson robot = OrderedJson::object();
  robot["shape"] = alternativeJson(shapeAlternatives(), r.shape);
  const OrderedJson own = tableJson(r, core::robotFields());  // start, goal, mass
  for (const auto& [key, value] : own.items()) robot[key] = value;
  robot["springs"] = tableJson(r.springs, core::springsFields());
  robot["material"] = tableJson(r.material, core::materialFields());
  robot["pressure"] = tableJson(r.pressure, core::pressureFields());
  robot["limits"] = tableJson(r.limits, core::limitsFields());
  j["robot"] = robot;
  j["roadmap"] = tableJson(c.roadmap, planning::roadmapFields());
  j["simulation"] = tableJson(c.simulation, planning::simulationFields());
  j["volume"] = tableJson(c.volume, solvers::volumeFields());
  j["contact"] = tableJson(c.contact, solvers::contactFields());
  j["contact"]["friction"] = tableJson(c.contact.friction, solvers::frictionFields());
  j["output"] = tableJson(c.output, core::outputFields());
  return j;
}

void emitYaml(YAML::Emitter& out, const OrderedJson& j) {
  if (j.is_object()) {
    out << YAML::BeginMap;
    for (const auto& [k, v] : j.items()) {
      out << YAML::Key << k << YAML::Value;
      emitYaml(out, v);
    }
    out << YAML::EndMap;
  } else if (j.is_array()) {
    const bool flat =
        std::all_of(j.begin(), j.end(), [](const auto& e) { return e.is_primitive(); });
    if (flat) out << YAML::Flow;
    out << YAML::BeginSeq;
    for (const auto& e : j) emitYaml(out, e);
    out << YAML::EndSeq;
  } else if (j.is_string()) {
    // Quoted, so that no YAML reader takes a name such as `yes` or `1e3` for a bool or number;
    // `auto` is a keyword of the config and reads better bare.
    const std::string s = j.get<std::string>();
    if (s == "auto")
      out << s;
    else
      out << YAML::DoubleQuoted << s;
  } else if (j.is_boolean()) {
    out << j.get<bool>();
  } else if (j.is_null()) {
    out << YAML::Null;
  } else {
    out << j.dump();  // nlohmann writes the shortest text that reads back to the same double
  }
}

}  // namespace config_detail

using namespace config_detail;

nlohmann::json configToJson(const core::ExperimentConfig& cfg) {
  return nlohmann::json(toOrderedJson(cfg));
}

std::string configToYaml(const core::ExperimentConfig& cfg) {
  YAML::Emitter out;
  emitYaml(out, toOrderedJson(cfg));
  return std::string(out.c_str()) + "\n";
}

}  // namespace softpath::experiments
