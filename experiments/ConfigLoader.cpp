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
#include "experiments/ConfigSections.h"
#include "experiments/YamlLimits.h"

namespace softpath::experiments {
namespace {

using namespace config_detail;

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
  record("robot.mass", node({"robot", "mass"}));
  record("robot.shape", node({"robot", "shape"}));
  record("robot.shape.mesh", node({"robot", "shape", "mesh"}));
  record("robot.shape.rod.radius", node({"robot", "shape", "rod", "radius"}));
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
    record(key + ".motion", item.IsMap() && item["motion"].IsDefined() ? item["motion"] : item);
  }
}

core::ExperimentConfig parseTree(const Ctx& ctx, const YAML::Node& root) {
  core::ExperimentConfig cfg;
  cfg.base_dir = ctx.base_dir.string();
  const Section top(ctx, root, "");
  for (const ConfigSection& s : configSections()) s.parse(top, cfg);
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
