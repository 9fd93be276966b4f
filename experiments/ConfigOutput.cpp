// The resolved config as ordered JSON (result.json's `config`) and as YAML, every default spelled
// out, in the key order of the config reference.
#include <algorithm>

#include "experiments/ConfigInternal.h"

namespace softpath::experiments {
namespace config_detail {
namespace {

OrderedJson vec(const Eigen::Vector3d& v) { return OrderedJson::array({v.x(), v.y(), v.z()}); }
OrderedJson orAuto(double v) { return core::isAuto(v) ? OrderedJson("auto") : OrderedJson(v); }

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
  robot["springs"]["stiffness"] = r.springs.stiffness;
  robot["springs"]["damping"] = r.springs.damping;
  robot["springs"]["bending"] = r.springs.bending;
  robot["pressure"]["nRT"] = orAuto(r.pressure.nRT);
  robot["pressure"]["bulk_ratio"] = r.pressure.bulk_ratio;
  robot["limits"]["max_strain"] = r.limits.max_strain;
  robot["limits"]["max_pressure_change"] = r.limits.max_pressure_change;
  auto& rm = j["roadmap"];
  rm["planner"] = c.roadmap.planner;
  rm["milestones"] = c.roadmap.milestones;
  rm["neighbors"] = c.roadmap.neighbors;
  rm["clearance_weight"] = c.roadmap.clearance_weight;
  rm["max_milestones"] = c.roadmap.max_milestones;
  rm["shortcut"] = c.roadmap.shortcut;
  rm["centering"] = c.roadmap.centering;
  rm["centering_distance"] = orAuto(c.roadmap.centering_distance);
  rm["max_time_s"] = c.roadmap.max_time_s;
  rm["sampler"] = c.roadmap.sampler;
  rm["sampler_distance"] = orAuto(c.roadmap.sampler_distance);
  rm["retract"] = c.roadmap.retract;
  rm["retract_distance"] = orAuto(c.roadmap.retract_distance);
  rm["squeeze_weight"] = c.roadmap.squeeze_weight;
  rm["squeeze_radius"] = orAuto(c.roadmap.squeeze_radius);
  auto& sim = j["simulation"];
  const auto& s = c.simulation;
  sim["integrator"] = s.integrator;
  sim["linear_solver"] = s.linear_solver;
  sim["refactor"] = s.refactor;
  sim["cholmod"] = s.cholmod;
  sim["cg_tolerance"] = s.cg_tolerance;
  sim["rtol"] = s.rtol;
  sim["atol"] = orAuto(s.atol);
  sim["dt"] = s.dt;
  sim["max_steps"] = s.max_steps;
  sim["goal_tolerance"] = orAuto(s.goal_tolerance);
  sim["path_gain"] = s.path_gain;
  sim["path_damping"] = orAuto(s.path_damping);
  sim["lookahead"] = orAuto(s.lookahead);
  sim["stall_time"] = s.stall_time;
  sim["max_wall_s"] = s.max_wall_s;
  sim["adaptive_drive"] = s.adaptive_drive;
  sim["gentle_retries"] = s.gentle_retries;
  sim["prune_radius"] = orAuto(s.prune_radius);
  j["volume"]["method"] = c.volume.method;
  j["volume"]["tolerance"] = c.volume.tolerance;
  j["volume"]["algorithm"] = c.volume.algorithm;
  j["volume"]["xtol_rel"] = c.volume.xtol_rel;
  j["volume"]["max_iterations"] = c.volume.max_iterations;
  j["contact"]["tolerance"] = orAuto(c.contact.tolerance);
  j["contact"]["penalty"] = c.contact.penalty;
  j["output"]["frames_every"] = c.output.frames_every;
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
