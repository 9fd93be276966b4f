#include "experiments/ConfigLoader.h"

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
#include "planning/MilestoneSamplers.h"
#include "planning/RoadmapBuilder.h"

namespace softpath::experiments {

// ---------------------------------------------------------------------------------- did you mean
// Optimal string alignment distance (edits and adjacent swaps), case-insensitive so that `nrt`
// finds `nRT`.
namespace {
std::size_t editDistance(const std::string& a, const std::string& b) {
  auto lower = [](std::string s) {
    for (auto& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return s;
  };
  const std::string x = lower(a), y = lower(b);
  std::vector<std::vector<std::size_t>> d(x.size() + 1, std::vector<std::size_t>(y.size() + 1));
  for (std::size_t i = 0; i <= x.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= y.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= x.size(); ++i)
    for (std::size_t j = 1; j <= y.size(); ++j) {
      const std::size_t cost = x[i - 1] == y[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && x[i - 1] == y[j - 2] && x[i - 2] == y[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[x.size()][y.size()];
}

}  // namespace

std::optional<std::string> didYouMean(const std::string& word, const std::vector<std::string>& cands) {
  // Long dotted keys tolerate more typos than short words.
  const std::size_t limit = std::max<std::size_t>(word.size() <= 3 ? 1 : word.size() <= 7 ? 2 : 3, word.size() / 6);
  std::optional<std::string> best;
  std::size_t best_d = limit + 1;
  for (const auto& c : cands) {
    const std::size_t dist = editDistance(word, c);
    if (dist < best_d) {
      best_d = dist;
      best = c;
    }
  }
  return best;
}

namespace {

namespace fs = std::filesystem;
using core::InputError;
using OrderedJson = nlohmann::ordered_json;

// ------------------------------------------------------------------------------------------ schema
// The key tree of the config file. It drives the unknown-key check, did-you-mean, the validation
// of --set paths and knownKeys(), so that these cannot drift apart from each other.
struct KeySpec {
  std::string name;
  std::vector<KeySpec> children;  // non-empty: a section (map), or the item keys of a list
  bool list = false;              // a list of maps whose keys are `children`
  bool section() const { return !list && !children.empty(); }
};

KeySpec leaf(std::string name) { return {std::move(name), {}, false}; }
KeySpec section(std::string name, std::vector<KeySpec> children) {
  return {std::move(name), std::move(children), false};
}
KeySpec listOf(std::string name, std::vector<KeySpec> item_keys) {
  return {std::move(name), std::move(item_keys), true};
}

const KeySpec& schema() {
  static const KeySpec root = section(
      "", {leaf("name"), leaf("seed"), section("workspace", {leaf("min"), leaf("max")}),
           listOf("obstacles",
                  {leaf("mesh"), leaf("scale"), leaf("translate"), leaf("rotate_deg"),
                   section("sphere", {leaf("center"), leaf("radius"), leaf("subdivisions")}),
                   section("box", {leaf("min"), leaf("max")}),
                   section("cup", {leaf("base_center"), leaf("outer_radius"), leaf("rim_radius"),
                                   leaf("cavity_radius"), leaf("height"), leaf("wall"),
                                   leaf("segments")})}),
           section("robot",
                   {section("shape",
                            {section("icosphere", {leaf("radius"), leaf("subdivisions")}),
                             section("cylinder", {leaf("radius"), leaf("length"), leaf("segments"),
                                                  leaf("rings"), leaf("axis"), leaf("round_ends")}),
                             leaf("mesh")}),
                    leaf("start"), leaf("goal"), leaf("mass"),
                    section("springs", {leaf("stiffness"), leaf("damping"), leaf("bending")}),
                    section("pressure", {leaf("nRT"), leaf("bulk_ratio")}),
                    section("limits", {leaf("max_strain"), leaf("max_pressure_change")})}),
           section("roadmap", {leaf("planner"), leaf("milestones"), leaf("neighbors"),
                               leaf("clearance_weight"), leaf("max_milestones"), leaf("shortcut"),
                               leaf("centering"), leaf("centering_distance"), leaf("max_time_s"),
                               leaf("sampler"), leaf("sampler_distance"), leaf("retract"),
                               leaf("retract_distance")}),
           section("simulation",
                   {leaf("integrator"), leaf("linear_solver"), leaf("refactor"), leaf("cholmod"), leaf("cg_tolerance"),
                    leaf("rtol"), leaf("atol"),
                    leaf("dt"), leaf("max_steps"),
                    leaf("goal_tolerance"), leaf("path_gain"), leaf("path_damping"),
                    leaf("lookahead"), leaf("stall_time"), leaf("max_wall_s"),
                    leaf("adaptive_drive"), leaf("gentle_retries"), leaf("prune_radius")}),
           section("volume", {leaf("method"), leaf("tolerance"), leaf("algorithm"), leaf("xtol_rel"),
                               leaf("max_iterations")}),
           section("contact", {leaf("tolerance"), leaf("penalty")}), section("output", {leaf("frames_every")})});
  return root;
}

const KeySpec* findChild(const KeySpec& spec, const std::string& name) {
  for (const auto& c : spec.children)
    if (c.name == name) return &c;
  return nullptr;
}

std::vector<std::string> childNames(const KeySpec& spec) {
  std::vector<std::string> names;
  for (const auto& c : spec.children) names.push_back(c.name);
  return names;
}

std::string join(const std::vector<std::string>& items, const std::string& sep = ", ") {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? sep : "") + items[i];
  return out;
}

std::string joinPath(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

// ----------------------------------------------------------------------------------- messages
struct Override {
  std::string path;  // concrete, e.g. obstacles[0].sphere.radius
  std::string text;  // as given on the command line
};

struct Ctx {
  std::string source;  // file name used in messages
  fs::path base_dir;
  std::vector<Override> overrides;  // applied so far, in order
};

bool pathCovers(const std::string& prefix, const std::string& key) {
  if (key.size() < prefix.size() || key.compare(0, prefix.size(), prefix) != 0) return false;
  return key.size() == prefix.size() || key[prefix.size()] == '.' || key[prefix.size()] == '[';
}

// "file:line" for values from the file, "file: --set k=v" for values that came from an override
// (their YAML marks point into the override text, not the file).
std::string location(const Ctx& ctx, const std::vector<std::string>& keys, const YAML::Node& at) {
  for (auto it = ctx.overrides.rbegin(); it != ctx.overrides.rend(); ++it)
    for (const auto& k : keys)
      if (!k.empty() && pathCovers(it->path, k)) return ctx.source + ": --set " + it->text;
  if (at.IsDefined()) {
    const YAML::Mark m = at.Mark();
    if (!m.is_null()) return ctx.source + ":" + std::to_string(m.line + 1);
  }
  return ctx.source;
}

[[noreturn]] void failRaw(const Ctx& ctx, const std::string& key, const YAML::Node& at,
                          const std::string& text, std::vector<std::string> related = {}) {
  related.insert(related.begin(), key);
  throw InputError(location(ctx, related, at) + ": " + text);
}

[[noreturn]] void failAt(const Ctx& ctx, const std::string& key, const YAML::Node& at,
                         const std::string& msg, std::vector<std::string> related = {}) {
  failRaw(ctx, key, at, key.empty() ? msg : key + ": " + msg, std::move(related));
}

std::string fmt(double v) {
  std::ostringstream os;
  os << std::setprecision(10) << v;
  return os.str();
}

std::string fmt(const Eigen::Vector3d& v) {
  return "[" + fmt(v.x()) + ", " + fmt(v.y()) + ", " + fmt(v.z()) + "]";
}

// --------------------------------------------------------------------------------- scalars
// A YAML scalar as a number; YAML's .nan/.inf spellings are numbers too, so that they are
// reported as "not finite" rather than "not a number".
std::optional<double> parseNumber(const std::string& s) {
  std::string t = s;
  bool negative = false;
  if (!t.empty() && (t[0] == '+' || t[0] == '-')) {
    negative = t[0] == '-';
    t.erase(0, 1);
  }
  if (t.empty() || t[0] == '+' || t[0] == '-') return std::nullopt;
  const double inf = std::numeric_limits<double>::infinity();
  if (t == ".inf" || t == ".Inf" || t == ".INF") return negative ? -inf : inf;
  if (t == ".nan" || t == ".NaN" || t == ".NAN") return std::numeric_limits<double>::quiet_NaN();
  double v = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (end != t.data() + t.size()) return std::nullopt;
  if (ec == std::errc::result_out_of_range)
    v = std::strtod(t.c_str(), nullptr);  // inf or ~0
  else if (ec != std::errc())
    return std::nullopt;
  return negative ? -v : v;
}

std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing (empty value)";
  if (n.IsSequence()) return "a list of " + std::to_string(n.size()) + " items";
  if (n.IsMap()) return "a map";
  if (parseNumber(n.Scalar())) return n.Scalar();
  return "'" + n.Scalar() + "'";
}

enum class Bound { Any, Positive, NonNegative, OpenUnit };

std::string expectedText(Bound b) {
  switch (b) {
    case Bound::Positive:
      return "a positive number";
    case Bound::NonNegative:
      return "a number >= 0";
    case Bound::OpenUnit:
      return "a number strictly between 0 and 1";
    case Bound::Any:
      break;
  }
  return "a number";
}

bool within(Bound b, double v) {
  switch (b) {
    case Bound::Positive:
      return v > 0.0;
    case Bound::NonNegative:
      return v >= 0.0;
    case Bound::OpenUnit:
      return v > 0.0 && v < 1.0;
    case Bound::Any:
      break;
  }
  return true;
}

// `loc` is the node whose line is reported: the value itself, or its key for an empty value
// (yaml-cpp marks an empty value at the next token, which may be lines further down).
double toNumber(const Ctx& ctx, const YAML::Node& n, const std::string& key, Bound b,
                bool allow_auto, const YAML::Node& loc) {
  const std::string expected = expectedText(b) + (allow_auto ? " or 'auto'" : "");
  if (!n.IsScalar()) failAt(ctx, key, loc, "expected " + expected + ", got " + describe(n));
  const std::string& s = n.Scalar();
  if (allow_auto && s == "auto") return core::kAuto;
  const auto v = parseNumber(s);
  if (!v) failAt(ctx, key, loc, "expected " + expected + ", got " + describe(n));
  if (!std::isfinite(*v))
    failAt(ctx, key, loc,
           "must be a finite number" + std::string(allow_auto ? " or 'auto'" : "") + ", got " + s);
  if (!within(b, *v)) failAt(ctx, key, loc, "must be " + expected + ", got " + s);
  return *v;
}

int toInteger(const Ctx& ctx, const YAML::Node& n, const std::string& key, long long lo,
              long long hi, const YAML::Node& loc) {
  const std::string expected = hi == INT_MAX && lo == 1   ? "a positive integer"
                               : hi == INT_MAX && lo == 0 ? "an integer >= 0"
                                                          : "an integer in " + std::to_string(lo) +
                                                                ".." + std::to_string(hi);
  if (!n.IsScalar()) failAt(ctx, key, loc, "expected " + expected + ", got " + describe(n));
  const auto v = parseNumber(n.Scalar());
  if (!v) failAt(ctx, key, loc, "expected " + expected + ", got " + describe(n));
  if (!std::isfinite(*v)) failAt(ctx, key, loc, "must be a finite number, got " + n.Scalar());
  if (*v != std::floor(*v)) failAt(ctx, key, loc, "expected " + expected + ", got " + n.Scalar());
  if (*v < static_cast<double>(lo))
    failAt(ctx, key, loc, "must be " + expected + ", got " + n.Scalar());
  if (*v > static_cast<double>(hi))
    failAt(ctx, key, loc,
           (hi == INT_MAX ? "must be at most " + std::to_string(hi) : "must be " + expected) +
               ", got " + n.Scalar());
  return static_cast<int>(*v);
}

std::string toString(const Ctx& ctx, const YAML::Node& n, const std::string& key,
                     const YAML::Node& loc) {
  if (!n.IsScalar()) failAt(ctx, key, loc, "expected a string, got " + describe(n));
  return n.Scalar();
}

Eigen::Vector3d toVec3(const Ctx& ctx, const YAML::Node& n, const std::string& key,
                       const YAML::Node& loc) {
  if (!n.IsSequence() || n.size() != 3)
    failAt(ctx, key, loc, "expected a list of 3 numbers [x, y, z], got " + describe(n));
  Eigen::Vector3d v;
  int i = 0;
  for (const auto& e : n) {
    v[i] = toNumber(ctx, e, key + "[" + std::to_string(i) + "]", Bound::Any, false, e);
    ++i;
  }
  return v;
}

// A mesh file path: relative paths are relative to the config file, and the file must exist so
// that a typo is caught before any work starts (the mesh itself is loaded elsewhere).
std::string toMeshPath(const Ctx& ctx, const YAML::Node& n, const std::string& key,
                       const YAML::Node& loc) {
  const std::string s = toString(ctx, n, key, loc);
  if (s.empty()) failAt(ctx, key, loc, "expected a mesh file path, got an empty string");
  fs::path p(s);
  const bool relative = p.is_relative();
  if (relative) p = ctx.base_dir / p;
  p = p.lexically_normal();
  std::error_code ec;
  const fs::file_status st = fs::status(p, ec);
  const std::string hint = relative
                               ? " (relative paths are resolved against the config file's folder " +
                                     ctx.base_dir.string() + ")"
                               : "";
  if (!fs::exists(st)) failAt(ctx, key, loc, "mesh file not found: " + p.string() + hint);
  if (fs::is_directory(st))
    failAt(ctx, key, loc, "expected a mesh file, got the directory " + p.string());
  return p.string();
}

// ---------------------------------------------------------------------------------- sections
// A map of the YAML tree with its dotted path; absent keys leave the struct defaults in place.
class Section {
 public:
  Section(const Ctx& ctx, YAML::Node node, std::string path, YAML::Node loc = YAML::Node())
      : ctx_(ctx), node_(std::move(node)), path_(std::move(path)), loc_(std::move(loc)) {
    if (!loc_.IsDefined() || loc_.IsNull()) loc_ = node_;
  }

  // The node to report for this section itself (its key when the section is empty).
  const YAML::Node& node() const { return loc_; }
  const std::string& path() const { return path_; }
  std::string path(const std::string& key) const { return joinPath(path_, key); }
  bool has(const std::string& key) const { return node_.IsMap() && node_[key].IsDefined(); }
  YAML::Node at(const std::string& key) const { return has(key) ? node_[key] : YAML::Node(); }
  Section sub(const std::string& key) const {
    return Section(ctx_, at(key), path(key), where(key));
  }
  // The node whose line is reported for `key`: its value, or the key itself when the value is
  // empty.
  YAML::Node where(const std::string& key) const {
    if (!has(key)) return YAML::Node();
    const YAML::Node value = at(key);
    if (!value.IsNull()) return value;
    for (const auto& kv : node_)
      if (kv.first.IsScalar() && kv.first.Scalar() == key) return kv.first;
    return value;
  }

  void require(const std::string& key) const {
    if (!has(key))
      failRaw(ctx_, path(key), YAML::Node(), "missing required key '" + path(key) + "'");
  }
  void number(const std::string& key, double& out, Bound b) const {
    if (has(key)) out = toNumber(ctx_, at(key), path(key), b, false, where(key));
  }
  void numberOrAuto(const std::string& key, double& out, Bound b) const {
    if (has(key)) out = toNumber(ctx_, at(key), path(key), b, true, where(key));
  }
  void integer(const std::string& key, int& out, long long lo, long long hi = INT_MAX) const {
    if (has(key)) out = toInteger(ctx_, at(key), path(key), lo, hi, where(key));
  }
  void boolean(const std::string& key, bool& out) const {
    if (!has(key)) return;
    const YAML::Node n = where(key);
    const std::string v = toString(ctx_, at(key), path(key), n);
    if (v == "true") out = true;
    else if (v == "false") out = false;
    else failAt(ctx_, path(key), n, "expected true or false, got '" + v + "'");
  }
  void vec3(const std::string& key, Eigen::Vector3d& out) const {
    if (has(key)) out = toVec3(ctx_, at(key), path(key), where(key));
  }
  void mesh(const std::string& key, std::string& out) const {
    if (has(key)) out = toMeshPath(ctx_, at(key), path(key), where(key));
  }
  // An enum-like string; `planned` values are known but not built yet, so they get their own
  // message instead of "unknown".
  void choice(const std::string& key, std::string& out, const std::vector<std::string>& valid,
              const std::vector<std::string>& planned = {}) const {
    if (!has(key)) return;
    const YAML::Node n = where(key);
    const std::string s = toString(ctx_, at(key), path(key), n);
    if (std::find(valid.begin(), valid.end(), s) != valid.end()) {
      out = s;
      return;
    }
    if (std::find(planned.begin(), planned.end(), s) != planned.end())
      failAt(ctx_, path(key), n,
             "'" + s + "' is not available in this build (available: " + join(valid) + ")");
    std::vector<std::string> all = valid;
    all.insert(all.end(), planned.begin(), planned.end());
    const auto guess = didYouMean(s, all);
    failAt(ctx_, path(key), n,
           "unknown value '" + s + "'" + (guess ? " (did you mean '" + *guess + "'?)" : "") +
               "; valid: " + join(valid) +
               (planned.empty() ? "" : " (planned, not in this build: " + join(planned) + ")"));
  }

  // Exactly one of `kinds` must be present; returns it.
  std::string oneOf(const std::vector<std::string>& kinds) const {
    std::vector<std::string> present;
    for (const auto& k : kinds)
      if (has(k)) present.push_back(k);
    if (present.empty())
      failAt(ctx_, path_, loc_, "needs exactly one of " + join(kinds) + ", got " + describe(node_));
    if (present.size() > 1)
      failAt(ctx_, path_, loc_,
             "has both '" + present[0] + "' and '" + present[1] + "'; give exactly one of " +
                 join(kinds));
    return present[0];
  }

 private:
  const Ctx& ctx_;
  YAML::Node node_;
  std::string path_;
  YAML::Node loc_;
};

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

// Keeps generated meshes to a size that fits in memory and time (a typo such as 24000 segments
// would otherwise look like a hang).
constexpr long long kMaxSegments = 1000;

core::ObstacleConfig parseObstacle(const Ctx& ctx, const YAML::Node& item,
                                   const std::string& path) {
  const Section s(ctx, item, path);
  core::ObstacleConfig o;
  const std::string kind = s.oneOf({"mesh", "sphere", "box", "cup"});
  if (kind != "mesh")
    for (const char* k : {"scale", "translate", "rotate_deg"})
      if (s.has(k))
        failAt(ctx, s.path(k), s.where(k), "only applies to mesh obstacles, this is a " + kind);
  if (kind == "mesh") {
    o.kind = core::ObstacleConfig::Kind::Mesh;
    s.mesh("mesh", o.mesh.mesh);
    s.number("scale", o.mesh.scale, Bound::Positive);
    s.vec3("translate", o.mesh.translate);
    s.vec3("rotate_deg", o.mesh.rotate_deg);
  } else if (kind == "sphere") {
    o.kind = core::ObstacleConfig::Kind::Sphere;
    const Section sp = s.sub("sphere");
    sp.vec3("center", o.sphere.center);
    sp.number("radius", o.sphere.radius, Bound::Positive);
    sp.integer("subdivisions", o.sphere.subdivisions, 0, 6);
  } else if (kind == "box") {
    o.kind = core::ObstacleConfig::Kind::Box;
    const Section b = s.sub("box");
    b.vec3("min", o.box.min);
    b.vec3("max", o.box.max);
    checkBox(ctx, b, o.box.min, o.box.max);
  } else {
    o.kind = core::ObstacleConfig::Kind::Cup;
    const Section c = s.sub("cup");
    auto& cup = o.cup;
    c.vec3("base_center", cup.base_center);
    c.number("outer_radius", cup.outer_radius, Bound::Positive);
    c.number("rim_radius", cup.rim_radius, Bound::Positive);
    c.number("cavity_radius", cup.cavity_radius, Bound::Positive);
    c.number("height", cup.height, Bound::Positive);
    c.number("wall", cup.wall, Bound::Positive);
    c.integer("segments", cup.segments, 3, kMaxSegments);
    // The solid is only closed and non-self-intersecting when rim < cavity < outer and the
    // floor and the rim lip fit in the height.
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
  return o;
}

void parseShape(const Ctx& ctx, const Section& s, core::RobotShapeConfig& shape) {
  const std::string kind = s.oneOf({"icosphere", "cylinder", "mesh"});
  if (kind == "icosphere") {
    shape.kind = core::RobotShapeConfig::Kind::Icosphere;
    const Section ico = s.sub("icosphere");
    ico.number("radius", shape.radius, Bound::Positive);
    ico.integer("subdivisions", shape.subdivisions, 0, 6);
  } else if (kind == "cylinder") {
    shape.kind = core::RobotShapeConfig::Kind::Cylinder;
    const Section cyl = s.sub("cylinder");
    cyl.number("radius", shape.radius, Bound::Positive);
    cyl.number("length", shape.length, Bound::Positive);
    cyl.integer("segments", shape.segments, 3, kMaxSegments);
    cyl.integer("rings", shape.rings, 2, kMaxSegments);
    cyl.vec3("axis", shape.axis);
    cyl.boolean("round_ends", shape.round_ends);
    if (shape.round_ends && shape.length < 2.0 * shape.radius)
      failAt(ctx, cyl.path("length"), cyl.where("length"), "must be at least twice the radius with round_ends: true");
    if (shape.axis.norm() == 0.0)
      failAt(ctx, cyl.path("axis"), cyl.where("axis"), "must not be the zero vector");
  } else {
    shape.kind = core::RobotShapeConfig::Kind::Mesh;
    s.mesh("mesh", shape.mesh);
  }
}

// A name becomes the output folder out/<name>, so only portable file-name characters.
void checkName(const Ctx& ctx, const Section& top, const std::string& name) {
  const YAML::Node n = top.where("name");
  if (name.empty()) failAt(ctx, "name", n, "must not be empty");
  const bool portable = std::all_of(name.begin(), name.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '.' || ch == '-';
  });
  if (!portable || name == "." || name == "..")
    failAt(ctx, "name", n,
           "'" + name +
               "' is not usable as a folder name; use only letters, digits, '_', '.' "
               "and '-'");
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
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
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
      const char ch = m.pos >= 0 && static_cast<std::size_t>(m.pos) < text.size() ? text[m.pos] : ' ';
      const std::string what = std::isgraph(static_cast<unsigned char>(ch)) ? std::string("'") + ch + "'" : "text";
      throw InputError(ctx.source + ":" + std::to_string(m.line + 1) + ": malformed YAML: unexpected " + what +
                       " at column " + std::to_string(m.column + 1) +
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
  auto record = [&](const std::string& key, const YAML::Node& n) { cfg.locations[key] = location(ctx, {key}, n); };
  record("workspace", node({"workspace"}));
  record("robot.start", node({"robot", "start"}));
  record("robot.goal", node({"robot", "goal"}));
  record("robot.shape", node({"robot", "shape"}));
  record("robot.shape.mesh", node({"robot", "shape", "mesh"}));
  record("simulation.dt", node({"simulation", "dt"}));
  record("simulation.integrator", node({"simulation", "integrator"}));
  const YAML::Node obstacles = node({"obstacles"});
  for (std::size_t i = 0; i < cfg.obstacles.size(); ++i) {
    const std::string key = "obstacles[" + std::to_string(i) + "]";
    const YAML::Node item = obstacles.IsSequence() && i < obstacles.size() ? obstacles[i] : YAML::Node();
    record(key, item);
    record(key + ".mesh", item.IsMap() && item["mesh"].IsDefined() ? item["mesh"] : item);
  }
}

core::ExperimentConfig parseTree(const Ctx& ctx, const YAML::Node& root) {
  core::ExperimentConfig cfg;
  cfg.base_dir = ctx.base_dir.string();
  const Section top(ctx, root, "");

  top.require("name");
  cfg.name = toString(ctx, top.at("name"), "name", top.where("name"));
  checkName(ctx, top, cfg.name);
  top.integer("seed", cfg.seed, 0);

  top.require("workspace");
  const Section ws = top.sub("workspace");
  ws.require("min");
  ws.require("max");
  ws.vec3("min", cfg.workspace.min);
  ws.vec3("max", cfg.workspace.max);
  checkBox(ctx, ws, cfg.workspace.min, cfg.workspace.max);

  if (top.has("obstacles")) {
    int i = 0;
    for (const auto& item : top.at("obstacles"))
      cfg.obstacles.push_back(parseObstacle(ctx, item, "obstacles[" + std::to_string(i++) + "]"));
  }

  const Section robot = top.sub("robot");
  auto& r = cfg.robot;
  if (robot.has("shape")) parseShape(ctx, robot.sub("shape"), r.shape);
  robot.require("start");
  robot.require("goal");
  robot.vec3("start", r.start);
  robot.vec3("goal", r.goal);
  checkInWorkspace(ctx, robot, "start", r.start, cfg.workspace);
  checkInWorkspace(ctx, robot, "goal", r.goal, cfg.workspace);
  robot.number("mass", r.mass, Bound::Positive);
  const Section springs = robot.sub("springs");
  springs.number("stiffness", r.springs.stiffness, Bound::Positive);
  springs.number("damping", r.springs.damping, Bound::NonNegative);
  springs.number("bending", r.springs.bending, Bound::NonNegative);
  const Section pressure = robot.sub("pressure");
  pressure.numberOrAuto("nRT", r.pressure.nRT, Bound::Positive);
  pressure.number("bulk_ratio", r.pressure.bulk_ratio, Bound::Positive);
  const Section limits = robot.sub("limits");
  limits.number("max_strain", r.limits.max_strain, Bound::Positive);
  limits.number("max_pressure_change", r.limits.max_pressure_change, Bound::Positive);

  const Section rm = top.sub("roadmap");
  rm.choice("planner", cfg.roadmap.planner, planning::RoadmapBuilder::names());
  rm.integer("milestones", cfg.roadmap.milestones, 1);
  rm.integer("neighbors", cfg.roadmap.neighbors, 1);
  rm.number("clearance_weight", cfg.roadmap.clearance_weight, Bound::NonNegative);
  rm.integer("max_milestones", cfg.roadmap.max_milestones, 1);
  rm.boolean("shortcut", cfg.roadmap.shortcut);
  rm.boolean("centering", cfg.roadmap.centering);
  rm.numberOrAuto("centering_distance", cfg.roadmap.centering_distance, Bound::Positive);
  rm.number("max_time_s", cfg.roadmap.max_time_s, Bound::Positive);
  rm.choice("sampler", cfg.roadmap.sampler, planning::milestoneSamplerNames());
  rm.numberOrAuto("sampler_distance", cfg.roadmap.sampler_distance, Bound::Positive);
  rm.boolean("retract", cfg.roadmap.retract);
  rm.numberOrAuto("retract_distance", cfg.roadmap.retract_distance, Bound::Positive);

  const Section sim = top.sub("simulation");
  auto& sc = cfg.simulation;
  sim.choice("integrator", sc.integrator, {"explicit", "implicit_euler", "cvode"});
  sim.choice("linear_solver", sc.linear_solver, {"cholmod", "ldlt", "cg", "klu"});
  // KLU factorises CVODE's full 6N Newton matrix; the other integrators solve 3N SPD systems.
  if (sc.linear_solver == "klu" && sc.integrator != "cvode")
    failAt(ctx, sim.path("linear_solver"), sim.where("linear_solver"),
           "'klu' works only with simulation.integrator: cvode (it factorises CVODE's full Newton matrix); " +
               (sc.integrator == "explicit" ? std::string("explicit uses no linear solver")
                                            : sc.integrator + " takes cholmod, ldlt or cg"),
           {sim.path("integrator")});
  sim.choice("refactor", sc.refactor, {"every_step", "when_needed", "never"}, {});
  // never factorises one constant matrix; cg has no factor to keep.
  if (sc.refactor == "never" && sc.integrator == "implicit_euler" && sc.linear_solver == "cg")
    failAt(ctx, sim.path("refactor"), sim.where("refactor"),
           "'never' needs a direct solver (simulation.linear_solver: cholmod or ldlt): it factorises one constant matrix",
           {sim.path("linear_solver")});
  sim.choice("cholmod", sc.cholmod, {"auto", "supernodal", "simplicial"}, {});
  sim.number("cg_tolerance", sc.cg_tolerance, Bound::OpenUnit);
  sim.number("rtol", sc.rtol, Bound::OpenUnit);
  sim.numberOrAuto("atol", sc.atol, Bound::Positive);
  sim.number("dt", sc.dt, Bound::Positive);
  sim.integer("max_steps", sc.max_steps, 1);
  sim.numberOrAuto("goal_tolerance", sc.goal_tolerance, Bound::Positive);
  sim.number("path_gain", sc.path_gain, Bound::NonNegative);
  sim.numberOrAuto("path_damping", sc.path_damping, Bound::NonNegative);
  sim.numberOrAuto("lookahead", sc.lookahead, Bound::Positive);
  sim.number("stall_time", sc.stall_time, Bound::Positive);
  sim.number("max_wall_s", sc.max_wall_s, Bound::Positive);
  sim.boolean("adaptive_drive", sc.adaptive_drive);
  sim.integer("gentle_retries", sc.gentle_retries, 0, 100);
  sim.numberOrAuto("prune_radius", sc.prune_radius, Bound::NonNegative);

  const Section vol = top.sub("volume");
  vol.choice("method", cfg.volume.method, {"local_pressure", "global_nlopt"});
  vol.number("tolerance", cfg.volume.tolerance, Bound::OpenUnit);
  vol.choice("algorithm", cfg.volume.algorithm, {"slsqp", "auglag_lbfgs", "ccsaq"});
  vol.number("xtol_rel", cfg.volume.xtol_rel, Bound::OpenUnit);
  vol.integer("max_iterations", cfg.volume.max_iterations, 1);

  auto contact = top.sub("contact");
  contact.numberOrAuto("tolerance", cfg.contact.tolerance, Bound::NonNegative);
  contact.number("penalty", cfg.contact.penalty, Bound::NonNegative);
  top.sub("output").integer("frames_every", cfg.output.frames_every, 0);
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

// ----------------------------------------------------------------------------------- --set
struct Token {
  std::string key;  // a map key, or
  int index = -1;   // a list index when >= 0
};

std::string tokensToPath(const std::vector<Token>& toks) {
  std::string out;
  for (const auto& t : toks) {
    if (t.index >= 0) {
      out.append("[").append(std::to_string(t.index)).append("]");
    } else {
      if (!out.empty()) out.append(".");
      out.append(t.key);
    }
  }
  return out;
}

// key(.key | [N])*
std::optional<std::vector<Token>> parseKeyPath(const std::string& s) {
  std::vector<Token> toks;
  std::size_t i = 0;
  while (i < s.size()) {
    std::size_t j = i;
    while (j < s.size() && s[j] != '.' && s[j] != '[' && s[j] != ']' &&
           !std::isspace(static_cast<unsigned char>(s[j])))
      ++j;
    if (j == i) return std::nullopt;
    toks.push_back({s.substr(i, j - i), -1});
    i = j;
    while (i < s.size() && s[i] == '[') {
      const std::size_t close = s.find(']', i);
      if (close == std::string::npos || close == i + 1) return std::nullopt;
      const std::string digits = s.substr(i + 1, close - i - 1);
      int idx = 0;
      const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), idx);
      if (ec != std::errc() || end != digits.data() + digits.size() || idx < 0) return std::nullopt;
      toks.push_back({"", idx});
      i = close + 1;
    }
    if (i < s.size()) {
      if (s[i] != '.' || i + 1 == s.size()) return std::nullopt;
      ++i;
    }
  }
  if (toks.empty()) return std::nullopt;
  return toks;
}

// Walks the schema along `toks`. On failure returns the message and, for an unknown key, the
// position of the bad token and the suggested replacement.
struct WalkError {
  std::string message;
  std::size_t token = 0;
  std::optional<std::string> guess;
};

std::optional<WalkError> walkSchema(const std::vector<Token>& toks) {
  const KeySpec* spec = &schema();
  bool in_item = false;  // spec is a list and an index has been given
  std::string walked;
  for (std::size_t i = 0; i < toks.size(); ++i) {
    const Token& t = toks[i];
    const bool value = !spec->list && !spec->section();
    const std::string whole = " (set it as a whole: --set " + walked + "=...)";
    if (t.index >= 0) {
      if (value) return WalkError{"'" + walked + "' is a single value" + whole, i, {}};
      if (!spec->list || in_item) return WalkError{"'" + walked + "' is not a list", i, {}};
      in_item = true;
    } else {
      if (spec->list && !in_item)
        return WalkError{"'" + walked + "' is a list: address an item as " + walked + "[N]", i, {}};
      if (value)
        return WalkError{
            "'" + walked + "' is a single value, it has no key '" + t.key + "'" + whole, i, {}};
      const KeySpec* child = findChild(*spec, t.key);
      if (!child) return WalkError{"unknown key", i, didYouMean(t.key, childNames(*spec))};
      spec = child;
      in_item = false;
    }
    std::vector<Token> prefix(toks.begin(), toks.begin() + static_cast<long>(i) + 1);
    walked = tokensToPath(prefix);
  }
  return std::nullopt;
}

[[noreturn]] void failOverride(const Ctx& ctx, const std::string& text, const std::string& msg) {
  throw InputError(ctx.source + ": --set " + text + ": " + msg);
}

void checkOverridePath(const Ctx& ctx, const std::vector<Token>& toks, const std::string& text) {
  const auto err = walkSchema(toks);
  if (!err) return;
  if (err->message != "unknown key") failOverride(ctx, text, err->message);
  const std::string typed = tokensToPath(toks);
  std::string hint;
  if (err->guess) {
    // Suggest the whole corrected path when the rest of it is valid, else up to the fixed key.
    std::vector<Token> fixed = toks;
    fixed[err->token].key = *err->guess;
    if (!walkSchema(fixed)) {
      hint = " (did you mean '" + tokensToPath(fixed) + "'?)";
    } else {
      fixed.resize(err->token + 1);
      hint = " (did you mean '" + tokensToPath(fixed) + "'?)";
    }
  } else {
    hint = " (see docs/config-reference.md for the keys)";
  }
  failOverride(ctx, text, "unknown key '" + typed + "'" + hint);
}

YAML::Node existingChild(const YAML::Node& map, const std::string& key) {
  // A const lookup of an absent key yields an invalid node that throws on use: return a valid,
  // undefined one instead.
  if (!map.IsDefined() || !map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node child = map[key];
  return child.IsDefined() ? child : YAML::Node(YAML::NodeType::Undefined);
}

// Setting one alternative of an exclusive choice (robot.shape.cylinder.radius, obstacles[1].box)
// drops the others, so that an override can switch the kind without a "has both" error.
void dropAlternatives(YAML::Node& root, const std::vector<Token>& toks) {
  auto drop = [](YAML::Node node, const std::vector<std::string>& keys) {
    if (!node.IsDefined() || !node.IsMap()) return;  // an absent key is an invalid node
    const YAML::Node& lookup = node;  // const access: non-const operator[] would add the key
    for (const auto& k : keys)
      if (lookup[k].IsDefined()) node.remove(k);
  };
  if (toks.size() >= 3 && toks[0].key == "robot" && toks[1].key == "shape") {
    const YAML::Node robot = existingChild(root, "robot");
    if (!robot.IsDefined()) return;
    YAML::Node shape = existingChild(robot, "shape");
    std::vector<std::string> others;
    for (const char* k : {"icosphere", "cylinder", "mesh"})
      if (toks[2].key != k) others.push_back(k);
    drop(shape, others);
  }
  if (toks.size() >= 3 && toks[0].key == "obstacles" && toks[1].index >= 0) {
    const YAML::Node list = existingChild(root, "obstacles");
    if (!list.IsSequence() || static_cast<std::size_t>(toks[1].index) >= list.size()) return;
    YAML::Node item = list[toks[1].index];
    const std::string& kind = toks[2].key;
    if (kind != "mesh" && kind != "sphere" && kind != "box" && kind != "cup") return;
    std::vector<std::string> others;
    for (const char* k : {"mesh", "sphere", "box", "cup"})
      if (kind != k) others.push_back(k);
    if (kind != "mesh") others.insert(others.end(), {"scale", "translate", "rotate_deg"});
    drop(item, others);
  }
}

// Sets toks[i..] below `node` to `value`, creating missing maps on the way. Nodes are taken by
// value: a YAML::Node copy refers to the same tree, whereas assigning one Node variable to
// another would overwrite the referenced node.
void assignPath(const Ctx& ctx, YAML::Node node, const std::vector<Token>& toks, std::size_t i,
                const YAML::Node& value, const std::string& text) {
  const Token& t = toks[i];
  const bool last = i + 1 == toks.size();
  const std::string here =
      tokensToPath(std::vector<Token>(toks.begin(), toks.begin() + static_cast<long>(i)));
  if (t.index < 0) {
    if (node.IsDefined() && !node.IsNull() && !node.IsMap())
      failOverride(ctx, text,
                   "'" + here + "' in the config is " + describe(node) +
                       ", not a map, so it has no key '" + t.key + "'");
    if (last) {
      node[t.key] = value;
      return;
    }
    assignPath(ctx, node[t.key], toks, i + 1, value, text);
    return;
  }
  if (node.IsDefined() && !node.IsNull() && !node.IsSequence())
    failOverride(ctx, text, "'" + here + "' in the config is " + describe(node) + ", not a list");
  const std::size_t size = node.IsSequence() ? node.size() : 0;
  const auto idx = static_cast<std::size_t>(t.index);
  if (idx > size)
    failOverride(ctx, text,
                 "'" + here + "' has " + std::to_string(size) + " items; index " +
                     std::to_string(idx) + " is out of range (" + std::to_string(size) +
                     " appends an item)");
  if (idx == size) {
    if (last) {
      node.push_back(value);
      return;
    }
    YAML::Node item(YAML::NodeType::Map);
    node.push_back(item);
    assignPath(ctx, item, toks, i + 1, value, text);
    return;
  }
  if (last) {
    node[idx] = value;
    return;
  }
  assignPath(ctx, node[idx], toks, i + 1, value, text);
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

void applyOverride(Ctx& ctx, YAML::Node& root, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos)
    failOverride(ctx, text, "expected key.path=value (e.g. --set simulation.dt=0.001)");
  const std::string key = trim(text.substr(0, eq)), value_text = trim(text.substr(eq + 1));
  const auto toks = parseKeyPath(key);
  if (!toks)
    failOverride(ctx, text,
                 "malformed key path '" + key +
                     "' (expected dotted keys and list indices, e.g. "
                     "obstacles[0].sphere.radius)");
  checkOverridePath(ctx, *toks, text);
  if (value_text.empty()) failOverride(ctx, text, "missing value after '='");
  YAML::Node value;
  try {
    value = YAML::Load(value_text);
  } catch (const YAML::ParserException& e) {
    failOverride(ctx, text, "cannot parse the value as YAML: " + e.msg);
  }
  dropAlternatives(root, *toks);
  assignPath(ctx, root, *toks, 0, value, text);
  ctx.overrides.push_back({tokensToPath(*toks), text});
}

// ------------------------------------------------------------------------------------- output
OrderedJson vec(const Eigen::Vector3d& v) { return OrderedJson::array({v.x(), v.y(), v.z()}); }
OrderedJson orAuto(double v) { return core::isAuto(v) ? OrderedJson("auto") : OrderedJson(v); }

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

void collectKeys(const KeySpec& spec, const std::string& path, std::vector<std::string>& out) {
  for (const auto& c : spec.children) {
    const std::string p = joinPath(path, c.name);
    out.push_back(p);
    if (c.list) {
      out.push_back(p + "[]");
      collectKeys(KeySpec{"", c.children, false}, p + "[]", out);
    } else {
      collectKeys(c, p, out);
    }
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
  std::ifstream in(p, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the config file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path + ": error while reading the config file");
  fs::path abs = fs::absolute(p, ec);
  if (ec) abs = p;
  return parseConfig(text.str(), path, abs.lexically_normal().parent_path().string(), overrides);
}

nlohmann::json configToJson(const core::ExperimentConfig& cfg) {
  return nlohmann::json(toOrderedJson(cfg));
}

std::string configToYaml(const core::ExperimentConfig& cfg) {
  YAML::Emitter out;
  emitYaml(out, toOrderedJson(cfg));
  return std::string(out.c_str()) + "\n";
}

std::vector<std::string> knownKeys() {
  std::vector<std::string> keys;
  collectKeys(schema(), "", keys);
  return keys;
}

}  // namespace softpath::experiments
