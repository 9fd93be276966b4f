#include "experiments/ConfigLoader.h"

#include "experiments/ConfigInternal.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>

#include "core/Error.h"
#include "core/InputLimits.h"
#include "experiments/ConfigAlternatives.h"
#include "experiments/ConfigFields.h"
#include "experiments/YamlLimits.h"
#include "planning/ConfigFields.h"
#include "solvers/ConfigFields.h"

namespace softpath::experiments {
namespace {

using namespace config_detail;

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
  return o;
}

void parseShape(const Ctx& ctx, const Section& s, core::RobotShapeConfig& shape) {
  parseAlternative(s, shapeAlternatives(), shape);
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

// yaml-cpp 0.7's LoadAll loops forever, allocating, when a ',' stands where a document's node
// should start (",", "[a]\n,", "!tag ,": found by fuzzing, tests/fuzz/regressions/config/): the
// parser reports an empty document and leaves the ',' unread, so every next document starts at
// the same place. Walking the documents with the parser alone finds that place without building
// anything; two documents starting at one position is that loop. The cap guards against any
// other input that yields documents without end.
class DocumentStarts final : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> marks;
  void OnDocumentStart(const YAML::Mark& mark) override { marks.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

void checkDocumentStarts(const Ctx& ctx, const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts starts;
  constexpr std::size_t kMaxDocuments = 1000;
  while (parser.HandleNextDocument(starts)) {
    const std::size_t n = starts.marks.size();
    if (n >= 2 && starts.marks[n - 1].pos == starts.marks[n - 2].pos) {
      const YAML::Mark& m = starts.marks[n - 1];
      const char ch =
          m.pos >= 0 && static_cast<std::size_t>(m.pos) < text.size() ? text[m.pos] : ' ';
      const std::string what =
          std::isgraph(static_cast<unsigned char>(ch)) ? std::string("'") + ch + "'" : "text";
      throw InputError(ctx.source + ":" + std::to_string(m.line + 1) +
                       ": malformed YAML: unexpected " + what + " at column " +
                       std::to_string(m.column + 1) +
                       (ch == ',' ? " (a ',' separates items only inside [...] or {...})" : ""));
    }
    if (n > kMaxDocuments)
      throw InputError(ctx.source + ": more than " + std::to_string(kMaxDocuments) +
                       " YAML documents; a config is a single document");
  }
}

// The locations of the keys checked after loading (experiments/Scene.cpp, Experiment.cpp).
void recordLocations(const Ctx& ctx, const YAML::Node& root, core::ExperimentConfig& cfg) {
  cfg.source = ctx.source;
  auto node = [&](std::initializer_list<std::string> keys) {
    YAML::Node n = root;  // reset(), not assignment: assigning a yaml-cpp node writes through
    for (const auto& k : keys) {
      const YAML::Node& cur = n;
      if (!cur.IsMap() || !cur[k].IsDefined()) return YAML::Node();
      n.reset(cur[k]);
    }
    return n;
  };
  auto record = [&](const std::string& key, const YAML::Node& n) {
    cfg.locations[key] = location(ctx, {key}, n);
  };
  record("workspace", node({"workspace"}));
  record("robot.start", node({"robot", "start"}));
  record("robot.goal", node({"robot", "goal"}));
  record("robot.shape", node({"robot", "shape"}));
  record("robot.shape.mesh", node({"robot", "shape", "mesh"}));
  record("simulation.dt", node({"simulation", "dt"}));
  record("simulation.integrator", node({"simulation", "integrator"}));
  record("roadmap.milestones", node({"roadmap", "milestones"}));
  record("roadmap.neighbors", node({"roadmap", "neighbors"}));
  record("obstacles", node({"obstacles"}));
  const YAML::Node obstacles = node({"obstacles"});
  for (std::size_t i = 0; i < cfg.obstacles.size(); ++i) {
    const std::string key = "obstacles[" + std::to_string(i) + "]";
    const YAML::Node item =
        obstacles.IsSequence() && i < obstacles.size() ? obstacles[i] : YAML::Node();
    record(key, item);
    record(key + ".mesh", item.IsMap() && item["mesh"].IsDefined() ? item["mesh"] : item);
  }
}

core::ExperimentConfig parseTree(const Ctx& ctx, const YAML::Node& root) {
  core::ExperimentConfig cfg;
  cfg.base_dir = ctx.base_dir.string();
  const Section top(ctx, root, "");

  parseFields(top, cfg, topLevelFields());
  checkName(ctx, top, cfg.name);

  if (planning::workspaceFields().required) top.require("workspace");
  const Section ws = top.sub("workspace");
  parseFields(ws, cfg.workspace, planning::workspaceFields());
  checkBox(ctx, ws, cfg.workspace.min, cfg.workspace.max);

  if (top.has("obstacles")) {
    int i = 0;
    for (const auto& item : top.at("obstacles"))
      cfg.obstacles.push_back(parseObstacle(ctx, item, "obstacles[" + std::to_string(i++) + "]"));
  }

  const Section robot = top.sub("robot");
  auto& r = cfg.robot;
  if (robot.has("shape")) parseShape(ctx, robot.sub("shape"), r.shape);
  parseFields(robot, r, core::robotFields());
  checkInWorkspace(ctx, robot, "start", r.start, cfg.workspace);
  checkInWorkspace(ctx, robot, "goal", r.goal, cfg.workspace);
  if (r.mass > core::kMaxMass)
    failAt(ctx, robot.path("mass"), robot.where("mass"),
           "must be at most 1e12 (mass-weighted sums overflow beyond), got " + fmt(r.mass));
  parseFields(robot.sub("springs"), r.springs, core::springsFields());
  parseFields(robot.sub("material"), r.material, core::materialFields());
  parseFields(robot.sub("pressure"), r.pressure, core::pressureFields());
  parseFields(robot.sub("limits"), r.limits, core::limitsFields());
  parseFields(top.sub("roadmap"), cfg.roadmap, planning::roadmapFields());

  const Section sim = top.sub("simulation");
  auto& sc = cfg.simulation;
  parseFields(sim, sc, planning::simulationFields());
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

  parseFields(top.sub("volume"), cfg.volume, solvers::volumeFields());
  const Section contact = top.sub("contact");
  parseFields(contact, cfg.contact, solvers::contactFields());
  const Section friction = contact.sub("friction");
  auto& fc = cfg.contact.friction;
  parseFields(friction, fc, solvers::frictionFields());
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
           {sim.path("integrator"), sim.path("refactor")});
  parseFields(top.sub("output"), cfg.output, core::outputFields());
  return cfg;
}

// Rejects keys the schema does not know (with a suggestion), duplicate keys (yaml-cpp keeps the
// first silently) and non-map sections, before any value is read: a misspelt section would
// otherwise surface as a confusing "missing required key".
void checkKeys(const Ctx& ctx, const YAML::Node& node, const KeySpec& spec,
               const std::string& path) {
  if (spec.list) {
    if (node.IsNull()) return;
    if (!node.IsSequence()) failAt(ctx, path, node, "expected a list, got " + describe(node));
    const KeySpec item{"", spec.children, false};
    int i = 0;
    for (const auto& e : node) checkKeys(ctx, e, item, path + "[" + std::to_string(i++) + "]");
    return;
  }
  if (!spec.section() || node.IsNull()) return;
  if (!node.IsMap())
    failAt(ctx, path, node,
           "expected a map with keys " + join(childNames(spec)) + ", got " + describe(node));
  std::set<std::string> seen;
  for (const auto& kv : node) {
    const YAML::Node& k = kv.first;
    if (!k.IsScalar())
      failRaw(ctx, path, k,
              "keys must be plain names, got " + describe(k) +
                  (path.empty() ? "" : " in '" + path + "'"));
    const std::string full = joinPath(path, k.Scalar());
    if (!seen.insert(k.Scalar()).second) failRaw(ctx, full, k, "duplicate key '" + full + "'");
    const KeySpec* child = findChild(spec, k.Scalar());
    if (!child) {
      const auto guess = didYouMean(k.Scalar(), childNames(spec));
      failRaw(ctx, full, k,
              "unknown key '" + full + "'" +
                  (guess ? " (did you mean '" + joinPath(path, *guess) + "'?)"
                         : " (valid keys here: " + join(childNames(spec)) + ")"));
    }
    checkKeys(ctx, kv.second, *child, full);
  }
}

}  // namespace

core::ExperimentConfig parseConfig(const std::string& yaml_text, const std::string& source_name,
                                   const std::string& base_dir,
                                   const std::vector<std::string>& overrides) {
  Ctx ctx;
  ctx.source = source_name.empty() ? "<config>" : source_name;
  std::error_code ec;
  fs::path base = fs::absolute(base_dir.empty() ? fs::path(".") : fs::path(base_dir), ec);
  if (ec) base = fs::path(base_dir);
  base = base.lexically_normal();
  if (!base.has_filename() && base.has_relative_path()) base = base.parent_path();
  ctx.base_dir = base;

  YAML::Node root;
  try {
    checkYamlText(ctx.source, yaml_text);
    checkDocumentStarts(ctx, yaml_text);
    const std::vector<YAML::Node> docs = YAML::LoadAll(yaml_text);
    if (docs.size() > 1)
      throw InputError(ctx.source + ": contains " + std::to_string(docs.size()) +
                       " YAML documents; a config is a single document");
    if (!docs.empty()) root = docs[0];
  } catch (const YAML::ParserException& e) {
    const std::string line = e.mark.is_null() ? "" : ":" + std::to_string(e.mark.line + 1);
    throw InputError(ctx.source + line + ": malformed YAML: " + e.msg);
  }
  try {
    if (root.IsDefined() && !root.IsNull() && !root.IsMap())
      failAt(ctx, "", root,
             "expected a map of config keys at the top level, got " + describe(root));
    for (const auto& o : overrides) applyOverride(ctx, root, o);
    if (!root.IsDefined() || root.IsNull())
      throw InputError(ctx.source +
                       ": the config is empty; required keys: name, workspace, robot.start, "
                       "robot.goal");
    checkKeys(ctx, root, schema(), "");
    core::ExperimentConfig cfg = parseTree(ctx, root);
    recordLocations(ctx, root, cfg);
    return cfg;
  } catch (const YAML::Exception& e) {
    // Only reachable through a yaml-cpp corner not covered above; still bad input, not a crash.
    throw InputError(ctx.source + ": " + e.what());
  }
}

core::ExperimentConfig loadConfig(const std::string& path,
                                  const std::vector<std::string>& overrides) {
  if (path.empty()) throw InputError("no config file given");
  const fs::path p(path);
  std::error_code ec;
  const fs::file_status st = fs::status(p, ec);
  if (!fs::exists(st)) throw InputError(path + ": config file not found");
  if (fs::is_directory(st))
    throw InputError(path + ": is a directory, expected a YAML config file");
  const std::string text =
      readYamlFile(path, "config file");  // a regular file, bounded: YamlLimits.h
  fs::path abs = fs::absolute(p, ec);
  if (ec) abs = p;
  return parseConfig(text, path, abs.lexically_normal().parent_path().string(), overrides);
}

}  // namespace softpath::experiments
