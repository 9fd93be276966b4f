// The resolved config as ordered JSON (result.json's `config`) and as YAML, every default spelled
// out, in the key order of the config reference.
#include <algorithm>

#include "experiments/ConfigInternal.h"
#include "planning/ConfigFields.h"
#include "solvers/ConfigFields.h"

namespace softpath::experiments {
namespace config_detail {
namespace {

OrderedJson vec(const Eigen::Vector3d& v) { return OrderedJson::array({v.x(), v.y(), v.z()}); }

}  // namespace

OrderedJson toOrderedJson(const core::ExperimentConfig& c) {
  OrderedJson j;
  j["name"] = c.name;
  j["seed"] = c.seed;
  j["workspace"]["min"] = vec(c.workspace.min);
  j["workspace"]["max"] = vec(c.workspace.max);
  j["obstacles"] = OrderedJson::array();
  for (const auto& o : c.obstacles) {
    OrderedJson item;
    switch (o.kind) {
      case core::ObstacleConfig::Kind::Mesh:
        item["mesh"] = o.mesh.mesh;
        item["scale"] = o.mesh.scale;
        item["translate"] = vec(o.mesh.translate);
        item["rotate_deg"] = vec(o.mesh.rotate_deg);
        break;
      case core::ObstacleConfig::Kind::Sphere:
        item["sphere"]["center"] = vec(o.sphere.center);
        item["sphere"]["radius"] = o.sphere.radius;
        item["sphere"]["subdivisions"] = o.sphere.subdivisions;
        break;
      case core::ObstacleConfig::Kind::Box:
        item["box"]["min"] = vec(o.box.min);
        item["box"]["max"] = vec(o.box.max);
        break;
      case core::ObstacleConfig::Kind::Cup: {
        auto& cup = item["cup"];
        cup["base_center"] = vec(o.cup.base_center);
        cup["outer_radius"] = o.cup.outer_radius;
        cup["rim_radius"] = o.cup.rim_radius;
        cup["cavity_radius"] = o.cup.cavity_radius;
        cup["height"] = o.cup.height;
        cup["wall"] = o.cup.wall;
        cup["segments"] = o.cup.segments;
        break;
      }
    }
    j["obstacles"].push_back(item);
  }
  const auto& r = c.robot;
  auto& shape = j["robot"]["shape"];
  switch (r.shape.kind) {
    case core::RobotShapeConfig::Kind::Icosphere:
      shape["icosphere"]["radius"] = r.shape.radius;
      shape["icosphere"]["subdivisions"] = r.shape.subdivisions;
      break;
    case core::RobotShapeConfig::Kind::Cylinder:
      shape["cylinder"]["radius"] = r.shape.radius;
      shape["cylinder"]["length"] = r.shape.length;
      shape["cylinder"]["segments"] = r.shape.segments;
      shape["cylinder"]["rings"] = r.shape.rings;
      shape["cylinder"]["round_ends"] = r.shape.round_ends;
      shape["cylinder"]["axis"] = vec(r.shape.axis);
      break;
    case core::RobotShapeConfig::Kind::Mesh:
      shape["mesh"] = r.shape.mesh;
      break;
  }
  auto& robot = j["robot"];
  robot["start"] = vec(r.start);
  robot["goal"] = vec(r.goal);
  robot["mass"] = r.mass;
  robot["springs"] = tableJson(r.springs, core::springsFields());
  robot["pressure"] = tableJson(r.pressure, core::pressureFields());
  robot["limits"] = tableJson(r.limits, core::limitsFields());
  j["roadmap"] = tableJson(c.roadmap, planning::roadmapFields());
  j["simulation"] = tableJson(c.simulation, planning::simulationFields());
  j["volume"] = tableJson(c.volume, solvers::volumeFields());
  j["contact"] = tableJson(c.contact, solvers::contactFields());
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
