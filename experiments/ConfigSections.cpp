// The config file's sections, in order (ConfigSections.h), with the checks that look at more than
// one key of a section, or at the sections before it.
#include "experiments/ConfigSections.h"

#include <cctype>
#include <cmath>

#include "core/InputLimits.h"
#include "core/MaterialPresets.h"
#include "experiments/ConfigAlternatives.h"
#include "experiments/ConfigFields.h"
#include "geometry/ConfigFields.h"
#include "planning/ConfigFields.h"
#include "solvers/ConfigFields.h"

namespace softpath::experiments::config_detail {
namespace {

const char* const kAxes[3] = {"x", "y", "z"};

// min < max in every coordinate, naming the first axis that fails.
void checkBox(const Ctx& ctx, const Section& s, const Eigen::Vector3d& min,
              const Eigen::Vector3d& max) {
  for (int a = 0; a < 3; ++a)
    if (!(min[a] < max[a]))
      failAt(ctx, s.path(), s.has("max") ? s.where("max") : s.node(),
             std::string("min.") + kAxes[a] + " = " + fmt(min[a]) + " must be less than max." +
                 kAxes[a] + " = " + fmt(max[a]),
             {s.path("min"), s.path("max")});
}

void checkInWorkspace(const Ctx& ctx, const Section& robot, const std::string& key,
                      const Eigen::Vector3d& p, const core::WorkspaceConfig& ws) {
  for (int a = 0; a < 3; ++a) {
    const bool below = p[a]<ws.min[a], above = p[a]> ws.max[a];
    if (!below && !above) continue;
    failAt(ctx, robot.path(key), robot.where(key),
           fmt(p) + " is outside the workspace " + fmt(ws.min) + " .. " + fmt(ws.max) + ": " +
               kAxes[a] + " = " + fmt(p[a]) + (below ? " < workspace.min." : " > workspace.max.") +
               kAxes[a] + " = " + fmt(below ? ws.min[a] : ws.max[a]),
           {"workspace.min", "workspace.max"});
  }
}

// The solid is only closed and non-self-intersecting when rim < cavity < outer and the floor and
// the rim lip fit in the height.
void checkCup(const Ctx& ctx, const Section& c, const core::CupObstacleConfig& cup) {
  auto fail = [&](const char* key, const std::string& msg) {
    failAt(ctx, c.path(key), c.has(key) ? c.where(key) : c.node(), msg);
  };
  if (!(cup.rim_radius < cup.cavity_radius))
    fail("rim_radius", "must be less than cavity_radius = " + fmt(cup.cavity_radius) +
                           " (the opening is narrower than the cavity), got " +
                           fmt(cup.rim_radius));
  if (!(cup.cavity_radius < cup.outer_radius))
    fail("cavity_radius", "must be less than outer_radius = " + fmt(cup.outer_radius) + ", got " +
                              fmt(cup.cavity_radius));
  if (!(2.0 * cup.wall < cup.height))
    fail("wall", "must be less than half the height = " + fmt(cup.height / 2) +
                     " (room for the floor and the rim lip), got " + fmt(cup.wall));
}

// obstacles[i].motion: a constant velocity or keyframes (geometry/ObstacleMotion.h), never both;
// keyframes non-empty, in increasing t, within the period when there is one.
core::MotionConfig parseMotion(const Ctx& ctx, const Section& m) {
  core::MotionConfig c;
  parseFields(m, c, geometry::velocityMotionFields());
  parseFields(m, c, geometry::keyframedMotionFields());
  const bool velocity = m.has("velocity") || m.has("angular_velocity") || m.has("pivot");
  if (!m.has("keyframes")) {
    if (m.has("period"))
      failAt(ctx, m.path("period"), m.where("period"), "only applies to a keyframed motion");
    if (!velocity) failAt(ctx, m.path(), m.node(), "needs velocity, angular_velocity or keyframes");
    return c;
  }
  const YAML::Node list = m.at("keyframes");
  const std::string path = m.path("keyframes");
  if (!list.IsSequence() || list.size() == 0)
    failAt(ctx, path, m.where("keyframes"),
           "must be a non-empty list of {t, translation, rotation}");
  for (const char* k : {"velocity", "angular_velocity", "pivot"})
    if (m.has(k))
      failAt(ctx, m.path(k), m.where(k),
             "only applies to a velocity motion, this one has keyframes");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Section k(ctx, list[i], path + "[" + std::to_string(i) + "]");
    core::MotionKeyframe f;
    parseFields(k, f, geometry::keyframeFields());
    if (!c.keyframes.empty() && !(f.t > c.keyframes.back().t))
      failAt(ctx, k.path("t"), k.where("t"),
             "must be greater than the previous keyframe's t = " + fmt(c.keyframes.back().t) +
                 ", got " + fmt(f.t));
    if (c.period > 0 && (f.t < 0 || f.t > c.period))
      failAt(ctx, k.path("t"), k.where("t"),
             "must lie in [0, period = " + fmt(c.period) + "], got " + fmt(f.t));
    c.keyframes.push_back(f);
  }
  return c;
}

core::ObstacleConfig parseObstacle(const Ctx& ctx, const YAML::Node& item,
                                   const std::string& path) {
  const Section s(ctx, item, path);
  core::ObstacleConfig o;
  parseAlternative(s, obstacleAlternatives(), o);
  if (o.kind == core::ObstacleConfig::Kind::Box) {
    const Section b = s.sub("box");
    checkBox(ctx, b, o.box.min, o.box.max);
  } else if (o.kind == core::ObstacleConfig::Kind::Cup) {
    checkCup(ctx, s.sub("cup"), o.cup);
  }
  if (s.has("motion")) o.motion = parseMotion(ctx, s.sub("motion"));
  return o;
}

void parseShape(const Ctx& ctx, const Section& s, core::RobotShapeConfig& shape) {
  parseAlternative(s, shapeAlternatives(), shape);
  if (shape.kind == core::RobotShapeConfig::Kind::Rod && shape.rod.axis.norm() == 0.0) {
    const Section rod = s.sub("rod");
    failAt(ctx, rod.path("axis"), rod.where("axis"), "must not be the zero vector");
  }
  if (shape.kind != core::RobotShapeConfig::Kind::Cylinder) return;
  const Section cyl = s.sub("cylinder");
  if (shape.round_ends && shape.length < 2.0 * shape.radius)
    failAt(ctx, cyl.path("length"), cyl.where("length"),
           "must be at least twice the radius with round_ends: true");
  if (shape.axis.norm() == 0.0)
    failAt(ctx, cyl.path("axis"), cyl.where("axis"), "must not be the zero vector");
}

// A name becomes the output folder out/<name>, so only portable file-name characters.
void checkName(const Ctx& ctx, const Section& top, const std::string& name) {
  const YAML::Node n = top.where("name");
  if (name.empty()) failAt(ctx, "name", n, "must not be empty");
  const bool portable = std::all_of(name.begin(), name.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '.' || ch == '-';
  });
  if (name == "." || name == "..")
    failAt(ctx, "name", n,
           "'" + name +
               "' names a folder that exists already (this one or its parent); use another name");
  if (!portable)
    failAt(ctx, "name", n,
           "'" + name +
               "' is not usable as a folder name; use only letters, digits, '_', '.' "
               "and '-'");
  // out/<name> must fit a file name (255 bytes on most file systems), with room for a suffix.
  constexpr std::size_t kMaxNameLength = 200;
  if (name.size() > kMaxNameLength)
    failAt(ctx, "name", n,
           std::to_string(name.size()) + " characters, more than the limit of " +
               std::to_string(kMaxNameLength) + " (it names the output folder out/<name>)");
}

void checkSimulation(const Section& sim, const core::ExperimentConfig& cfg) {
  const Ctx& ctx = sim.ctx();
  const auto& sc = cfg.simulation;
  // KLU factorises CVODE's full 6N Newton matrix; the other integrators solve 3N SPD systems.
  if (sc.linear_solver == "klu" && sc.integrator != "cvode")
    failAt(ctx, sim.path("linear_solver"), sim.where("linear_solver"),
           "'klu' works only with simulation.integrator: cvode (it factorises CVODE's full Newton "
           "matrix); " +
               (sc.integrator == "explicit" ? std::string("explicit uses no linear solver")
                                            : sc.integrator + " takes cholmod, ldlt or cg"),
           {sim.path("integrator")});
  // never factorises one constant matrix; cg has no factor to keep.
  if (sc.refactor == core::RefactorPolicy::kNever && sc.integrator == "implicit_euler" &&
      sc.linear_solver == "cg")
    failAt(ctx, sim.path("refactor"), sim.where("refactor"),
           "'never' needs a direct solver (simulation.linear_solver: cholmod or ldlt): it "
           "factorises one constant matrix",
           {sim.path("linear_solver")});
}

void checkFriction(const Section& friction, const core::ExperimentConfig& cfg) {
  const Ctx& ctx = friction.ctx();
  const auto& fc = cfg.contact.friction;
  const auto& sc = cfg.simulation;
  if (!std::isnan(fc.kinetic_coefficient) && fc.kinetic_coefficient > fc.static_coefficient)
    failAt(ctx, friction.path("kinetic"), friction.where("kinetic"),
           "must be at most contact.friction.static (" + fmt(fc.static_coefficient) +
               "): a sliding contact does not hold harder than a sticking one, got " +
               fmt(fc.kinetic_coefficient),
           {friction.path("static")});
  // Friction enters the linearised implicit step (the secant of solvers/Friction.h).
  if (fc.static_coefficient > 0 &&
      (sc.integrator != "implicit_euler" || sc.refactor == core::RefactorPolicy::kNever))
    failAt(ctx, friction.path("static"), friction.where("static"),
           "needs simulation.integrator: implicit_euler with simulation.refactor: every_step or "
           "when_needed (friction enters the linearised implicit step), got " +
               sc.integrator + (sc.integrator == "implicit_euler" ? " with never" : ""),
           {"simulation.integrator", "simulation.refactor"});
}

void checkRobot(const Section& robot, const core::ExperimentConfig& cfg) {
  const Ctx& ctx = robot.ctx();
  const auto& r = cfg.robot;
  checkInWorkspace(ctx, robot, "start", r.start, cfg.workspace);
  checkInWorkspace(ctx, robot, "goal", r.goal, cfg.workspace);
  if (r.mass > core::kMaxMass)
    failAt(ctx, robot.path("mass"), robot.where("mass"),
           "must be at most 1e12 (mass-weighted sums overflow beyond), got " + fmt(r.mass));
}

ConfigSection topLevelSection() {
  ConfigSection s;
  s.reference_name = "top level";
  s.keys = [] { return KeySpec{"", tableLeaves(topLevelFields()), false}; };
  s.parse = [](const Section& top, core::ExperimentConfig& cfg) {
    parseFields(top, cfg, topLevelFields());
    checkName(top.ctx(), top, cfg.name);
  };
  s.json = [](const core::ExperimentConfig& cfg) { return tableJson(cfg, topLevelFields()); };
  s.reference = [] { return kTableHeader + tableRows(topLevelFields(), false); };
  return s;
}

ConfigSection obstaclesSection() {
  ConfigSection s;
  s.path = s.reference_name = "obstacles";
  s.keys = [] {
    std::vector<KeySpec> item = alternativesSpec(obstacleAlternatives());
    item.push_back(motionSpec());
    return KeySpec{"obstacles", std::move(item), true};
  };
  s.parse = [](const Section& top, core::ExperimentConfig& cfg) {
    if (!top.has("obstacles")) return;
    int i = 0;
    for (const auto& item : top.at("obstacles"))
      cfg.obstacles.push_back(
          parseObstacle(top.ctx(), item, "obstacles[" + std::to_string(i++) + "]"));
  };
  s.json = [](const core::ExperimentConfig& cfg) {
    OrderedJson list = OrderedJson::array();
    for (const auto& o : cfg.obstacles) {
      OrderedJson item = alternativeJson(obstacleAlternatives(), o);
      if (o.motion) item["motion"] = motionJson(*o.motion);
      list.push_back(std::move(item));
    }
    return list;
  };
  s.reference = [] {
    return kTableHeader + sectionRow("obstacles", "list", "`[]`", "The obstacles.") +
           alternativeRows(obstacleAlternatives()) + motionRows();
  };
  return s;
}

ConfigSection shapeSection() {
  ConfigSection s;
  s.path = s.reference_name = "robot.shape";
  s.keys = [] { return KeySpec{"shape", alternativesSpec(shapeAlternatives()), false}; };
  s.parse = [](const Section& top, core::ExperimentConfig& cfg) {
    const Section robot = top.sub("robot");
    if (robot.has("shape")) parseShape(top.ctx(), robot.sub("shape"), cfg.robot.shape);
  };
  s.json = [](const core::ExperimentConfig& cfg) {
    return alternativeJson(shapeAlternatives(), cfg.robot.shape);
  };
  s.reference = [] { return kTableHeader + alternativeRows(shapeAlternatives()); };
  return s;
}

// robot.material: a preset's values go in first, so that the section's other keys override them.
ConfigSection materialSection() {
  ConfigSection s = tableSection(
      core::materialFields, [](auto& c) -> auto& { return c.robot.material; });
  s.parse = [](const Section& top, core::ExperimentConfig& cfg) {
    const Section material = sectionAt(top, {"robot", "material"});
    std::string preset = cfg.robot.material.preset;
    material.choice("preset", preset, core::materialPresetChoices());
    core::applyMaterialPreset(preset, cfg.robot.material);
    parseFields(material, cfg.robot.material, core::materialFields());
  };
  return s;
}

}  // namespace

namespace {
// Section holds a reference, so it is not assignable: the walk recurses.
Section sectionBelow(const Section& at, const std::vector<std::string>& names, std::size_t k) {
  return k == names.size() ? at : sectionBelow(at.sub(names[k]), names, k + 1);
}
}  // namespace

Section sectionAt(const Section& top, const std::vector<std::string>& names) {
  return sectionBelow(top, names, 0);
}

const std::vector<ConfigSection>& configSections() {
  static const std::vector<ConfigSection> sections = {
      topLevelSection(),
      tableSection(
          planning::workspaceFields, [](auto& c) -> auto& { return c.workspace; },
          [](const Section& ws, const core::ExperimentConfig& cfg) {
            checkBox(ws.ctx(), ws, cfg.workspace.min, cfg.workspace.max);
          }),
      obstaclesSection(),
      shapeSection(),
      tableSection(
          core::robotFields, [](auto& c) -> auto& { return c.robot; }, checkRobot),
      tableSection(
          core::springsFields, [](auto& c) -> auto& { return c.robot.springs; }),
      materialSection(),
      tableSection(
          core::pressureFields, [](auto& c) -> auto& { return c.robot.pressure; }),
      tableSection(
          core::limitsFields, [](auto& c) -> auto& { return c.robot.limits; }),
      tableSection(
          planning::roadmapFields, [](auto& c) -> auto& { return c.roadmap; }),
      tableSection(
          planning::simulationFields, [](auto& c) -> auto& { return c.simulation; },
          checkSimulation),
      tableSection(
          solvers::volumeFields, [](auto& c) -> auto& { return c.volume; }),
      tableSection(
          solvers::contactFields, [](auto& c) -> auto& { return c.contact; }),
      tableSection(
          solvers::frictionFields, [](auto& c) -> auto& { return c.contact.friction; },
          checkFriction),
      tableSection(
          core::outputFields, [](auto& c) -> auto& { return c.output; }),
  };
  return sections;
}

}  // namespace softpath::experiments::config_detail
