// `softpath sweep`, the sweep file: reading and validating it into a SweepPlan (docs/sweeps.md).
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <set>

#include "core/Error.h"
#include "experiments/ConfigLoader.h"
#include "experiments/Sweep.h"
#include "experiments/SweepInternal.h"
#include "experiments/YamlLimits.h"

namespace softpath::experiments {

std::string sweep_detail::lastComponent(const std::string& key) {
  const std::size_t dot = key.rfind('.');
  std::string last = dot == std::string::npos ? key : key.substr(dot + 1);
  const std::size_t bracket = last.find('[');
  return bracket == std::string::npos ? last : last.substr(0, bracket);
}

namespace {

namespace fs = std::filesystem;
using core::InputError;
using namespace sweep_detail;

// `obstacles[0].cup.wall` -> `obstacles[].cup.wall`, the form knownKeys() lists.
std::string schemaForm(const std::string& key) {
  std::string out;
  for (std::size_t i = 0; i < key.size(); ++i) {
    out += key[i];
    if (key[i] == '[') {
      std::size_t j = i + 1;
      while (j < key.size() && std::isdigit(static_cast<unsigned char>(key[j]))) ++j;
      if (j < key.size() && key[j] == ']' && j > i + 1) i = j - 1;
    }
  }
  return out;
}

// --------------------------------------------------------------------------------- sweep file
const std::vector<std::string> kTopKeys = {"name",   "base", "seeds",  "parameters",
                                           "groups", "set",  "exclude"};

struct Source {
  std::string file;
  std::string at(const YAML::Node& n) const {
    const YAML::Mark m = n.Mark();
    return m.is_null() || m.line < 0 ? file : file + ":" + std::to_string(m.line + 1);
  }
  [[noreturn]] void fail(const YAML::Node& where, const std::string& msg) const {
    throw InputError(at(where) + ": " + msg);
  }
};

// A value as `--set` takes it: scalars as written, lists and maps in YAML flow style.
std::string valueText(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  if (n.IsNull()) return "~";
  YAML::Emitter e;
  e.SetSeqFormat(YAML::Flow);
  e.SetMapFormat(YAML::Flow);
  e << n;
  return e.c_str();
}

void checkConfigKey(const Source& src, const YAML::Node& key_node, const std::string& section,
                    const std::vector<std::string>& known) {
  const std::string key = key_node.Scalar();
  if (std::find(known.begin(), known.end(), schemaForm(key)) != known.end()) return;
  std::string hint;
  if (auto guess = didYouMean(schemaForm(key), known)) {
    hint = " (did you mean '" + *guess + "'?)";
  } else {
    for (const auto& k : known)
      if (k.find('.') != std::string::npos && lastComponent(k) == lastComponent(key) &&
          k.find("[]") == std::string::npos) {
        hint = " (did you mean '" + k + "'?)";
        break;
      }
    if (hint.empty()) hint = " (see docs/config-reference.md for the keys)";
  }
  src.fail(key_node, section + ": unknown config key '" + key + "'" + hint);
}

using Block = SweepRuns::Block;

Block readBlock(const Source& src, const YAML::Node& node, const std::string& section,
                const std::vector<std::string>& known) {
  if (!node.IsMap()) src.fail(node, section + ": must be a map of config keys to lists of values");
  Block block;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.Scalar();
    const std::string where = section + "." + key;
    checkConfigKey(src, it->first, section, known);
    const YAML::Node values = it->second;
    if (!values.IsSequence())
      src.fail(it->first, where + ": must be a list of values (a fixed value goes under `set`)");
    if (values.size() == 0) src.fail(it->first, where + ": empty list: it would drop every run");
    std::vector<std::string> texts;
    for (const auto& v : values) {
      const std::string t = valueText(v);
      if (std::find(texts.begin(), texts.end(), t) != texts.end())
        src.fail(v, where + ": value '" + t + "' repeats");
      texts.push_back(t);
    }
    block.emplace_back(key, std::move(texts));
  }
  return block;
}

bool hasKey(const Block& b, const std::string& key) {
  return std::any_of(b.begin(), b.end(), [&](const auto& kv) { return kv.first == key; });
}

struct ExcludeRule {
  std::vector<std::pair<std::string, std::vector<std::string>>>
      match;  // every key must take one of its values
  bool matches(const std::vector<std::pair<std::string, std::string>>& combo) const {
    // A named reference, not a structured binding: clang 14 cannot capture a binding in a lambda.
    for (const auto& rule : match) {
      const std::string& key = rule.first;
      const std::vector<std::string>& values = rule.second;
      auto it =
          std::find_if(combo.begin(), combo.end(), [&](const auto& kv) { return kv.first == key; });
      if (it == combo.end() || std::find(values.begin(), values.end(), it->second) == values.end())
        return false;
    }
    return true;
  }
};

YAML::Node parseSweepFile(const Source& src) {
  const std::string text = readYamlFile(src.file, "sweep file");  // regular, bounded: YamlLimits.h
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    const std::string line = e.mark.is_null() ? "" : ":" + std::to_string(e.mark.line + 1);
    throw InputError(src.file + line + ": malformed YAML: " + e.msg);
  }
  if (!root.IsMap())
    throw InputError(src.file +
                     ": a sweep file is a map with `base` and `parameters` (docs/sweeps.md)");
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (std::find(kTopKeys.begin(), kTopKeys.end(), key) == kTopKeys.end()) {
      const auto guess = didYouMean(key, kTopKeys);
      src.fail(it->first,
               "unknown key '" + key + "'" + (guess ? " (did you mean '" + *guess + "'?)" : "") +
                   " (a sweep file has: name, base, seeds, parameters, groups, set, exclude)");
    }
  }
  return root;
}

std::string readName(const Source& src, const YAML::Node& root) {
  if (!root["name"]) return fs::path(src.file).stem().string();
  const YAML::Node node = root["name"];
  if (!node.IsScalar() || node.Scalar().empty()) src.fail(node, "name: must be a word");
  const std::string name = node.Scalar();
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      src.fail(node, "name: '" + name + "' may hold only letters, digits, '_', '-' and '.'");
  if (name == "." || name == "..") src.fail(node, "name: '" + name + "' is not a name");
  return name;
}

// Base configs, relative to the sweep file.
std::vector<SweepRuns::Base> readBases(const Source& src, const YAML::Node& root) {
  const YAML::Node base = root["base"];
  if (!base) throw InputError(src.file + ": base: required (the config files to sweep over)");
  std::vector<YAML::Node> nodes;
  if (base.IsScalar())
    nodes.push_back(base);
  else if (base.IsSequence())
    for (const auto& b : base) nodes.push_back(b);
  else
    src.fail(base, "base: must be a config file or a list of them");
  if (nodes.empty()) src.fail(base, "base: empty list: it would drop every run");
  const fs::path dir = fs::absolute(fs::path(src.file)).parent_path();
  std::vector<SweepRuns::Base> bases;
  std::error_code ec;
  for (const auto& b : nodes) {
    if (!b.IsScalar() || b.Scalar().empty())
      src.fail(b, "base: every entry must be a config file path");
    const fs::path p = fs::path(b.Scalar()).is_absolute() ? fs::path(b.Scalar()) : dir / b.Scalar();
    if (!fs::is_regular_file(p, ec))
      src.fail(b, "base: config '" + b.Scalar() + "' not found (looked for " +
                      p.lexically_normal().string() + ")");
    SweepRuns::Base entry{b.Scalar(), p.lexically_normal().string(), p.stem().string()};
    for (const auto& other : bases)
      if (other.stem == entry.stem)
        src.fail(b, "base: '" + entry.written + "' and '" + other.written + "' share the name '" +
                        entry.stem + "', which starts their run ids: rename one");
    bases.push_back(entry);
  }
  return bases;
}

// `seeds`: appended to every block as the key `seed`.
void readSeeds(const Source& src, const YAML::Node& seeds, std::vector<Block>& blocks) {
  if (!seeds.IsSequence()) src.fail(seeds, "seeds: must be a list of non-negative integers");
  if (seeds.size() == 0) src.fail(seeds, "seeds: empty list: it would drop every run");
  for (const auto& b : blocks)
    if (hasKey(b, "seed"))
      src.fail(seeds, "seeds: `seed` is swept under parameters too: give it once");
  std::vector<std::string> texts;
  for (const auto& s : seeds) {
    long long v = -1;
    try {
      v = s.as<long long>();
    } catch (const YAML::Exception&) {}
    if (!s.IsScalar() || v < 0)
      src.fail(s, "seeds: '" + valueText(s) + "' is not a non-negative integer");
    const std::string t = std::to_string(v);
    if (std::find(texts.begin(), texts.end(), t) != texts.end())
      src.fail(s, "seeds: " + t + " repeats");
    texts.push_back(t);
  }
  for (auto& b : blocks) b.emplace_back("seed", texts);
}

// Swept keys: `parameters` for every run, each of `groups` crossed with them separately.
std::vector<Block> readBlocks(const Source& src, const YAML::Node& root,
                              const std::vector<std::string>& known) {
  Block common;
  if (root["parameters"]) common = readBlock(src, root["parameters"], "parameters", known);
  std::vector<Block> blocks;
  if (const YAML::Node groups = root["groups"]) {
    if (!groups.IsSequence())
      src.fail(groups, "groups: must be a list of maps of config keys to lists of values");
    if (groups.size() == 0) src.fail(groups, "groups: empty list: it would drop every run");
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const std::string section = "groups[" + std::to_string(g) + "]";
      Block group = readBlock(src, groups[g], section, known);
      for (auto it = groups[g].begin(); it != groups[g].end(); ++it)
        if (hasKey(common, it->first.Scalar()))
          src.fail(it->first,
                   section + "." + it->first.Scalar() + ": already swept under `parameters`");
      // The group's keys pick the method, so they lead; the shared parameters vary inside it.
      group.insert(group.end(), common.begin(), common.end());
      blocks.push_back(std::move(group));
    }
  } else {
    blocks.push_back(common);
  }
  if (const YAML::Node seeds = root["seeds"]) readSeeds(src, seeds, blocks);
  return blocks;
}

// Columns in file order: a key first seen in a later group goes right after the key before it
// there, so that `integrator, linear_solver, dt` stays in that order beside a group without a
// solver. Seeds vary fastest in the run order but are listed last among the columns either way.
std::vector<std::string> orderColumns(const std::vector<Block>& blocks) {
  std::vector<std::string> cols;
  for (const auto& b : blocks)
    for (std::size_t j = 0; j < b.size(); ++j) {
      if (std::find(cols.begin(), cols.end(), b[j].first) != cols.end()) continue;
      auto at = j == 0 ? cols.end() : std::find(cols.begin(), cols.end(), b[j - 1].first) + 1;
      cols.insert(at, b[j].first);
    }
  if (auto it = std::find(cols.begin(), cols.end(), "seed"); it != cols.end()) {
    cols.erase(it);
    cols.push_back("seed");
  }
  return cols;
}

// The fixed overrides of `set`, as `key=value`.
std::vector<std::string> readFixed(const Source& src, const YAML::Node& root,
                                   const std::vector<std::string>& columns,
                                   const std::vector<std::string>& known) {
  std::vector<std::string> fixed;
  const YAML::Node set = root["set"];
  if (!set) return fixed;
  if (!set.IsMap()) src.fail(set, "set: must be a map of config keys to values");
  for (auto it = set.begin(); it != set.end(); ++it) {
    const std::string key = it->first.Scalar();
    checkConfigKey(src, it->first, "set", known);
    if (std::find(columns.begin(), columns.end(), key) != columns.end())
      src.fail(it->first, "set." + key + ": also swept: give it in one place");
    fixed.push_back(key + "=" + valueText(it->second));
  }
  return fixed;
}

ExcludeRule readExcludeRule(const Source& src, const YAML::Node& rule, const std::string& section,
                            const std::vector<std::string>& columns,
                            const std::vector<Block>& blocks) {
  if (!rule.IsMap() || rule.size() == 0)
    src.fail(rule, section + ": must be a map of swept keys to a value or a list of values");
  ExcludeRule er;
  for (auto it = rule.begin(); it != rule.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (std::find(columns.begin(), columns.end(), key) == columns.end()) {
      const auto guess = didYouMean(key, columns);
      src.fail(it->first, section + "." + key + ": not a swept key" +
                              (guess ? " (did you mean '" + *guess + "'?)" : ""));
    }
    std::set<std::string> swept;
    for (const auto& b : blocks)
      for (const auto& [k, v] : b)
        if (k == key) swept.insert(v.begin(), v.end());
    std::vector<std::string> values;
    const YAML::Node vs = it->second;
    if (vs.IsSequence())
      for (const auto& v : vs) values.push_back(valueText(v));
    else
      values.push_back(valueText(vs));
    if (values.empty())
      src.fail(it->first, section + "." + key + ": empty list: the rule would match nothing");
    for (const auto& v : values)
      if (!swept.count(v))
        src.fail(it->first, section + "." + key + ": '" + v + "' is not one of the swept values");
    er.match.emplace_back(key, values);
  }
  return er;
}

// Exclusion rules: a combination that matches every key of a rule is dropped.
std::vector<ExcludeRule> readExcludeRules(const Source& src, const YAML::Node& root,
                                          const std::vector<std::string>& columns,
                                          const std::vector<Block>& blocks) {
  std::vector<ExcludeRule> rules;
  const YAML::Node exclude = root["exclude"];
  if (!exclude) return rules;
  if (!exclude.IsSequence())
    src.fail(exclude, "exclude: must be a list of rules such as {simulation.integrator: explicit}");
  for (std::size_t r = 0; r < exclude.size(); ++r)
    rules.push_back(
        readExcludeRule(src, exclude[r], "exclude[" + std::to_string(r) + "]", columns, blocks));
  return rules;
}

// Every run's config, in-process: a bad combination stops the sweep before anything runs.
void checkRunConfigs(const SweepPlan& plan, const std::atomic<bool>* stop, bool progress) {
  std::size_t checked = 0;
  const std::size_t total = plan.runs.size();
  auto last_print = std::chrono::steady_clock::now();
  auto clearProgress = [&] {
    if (progress) std::printf("\r%60s\r", ""), std::fflush(stdout);
  };
  for (const SweepRun& r : plan.runs) {
    if (stop && stop->load()) {
      clearProgress();
      throw core::Interrupted(plan.source + ": interrupted while checking its runs (" +
                              std::to_string(checked) + " of " + std::to_string(total) +
                              " checked); nothing ran");
    }
    if (progress &&
        std::chrono::steady_clock::now() - last_print > std::chrono::milliseconds(200)) {
      last_print = std::chrono::steady_clock::now();
      std::printf("\r  checking runs %zu / %zu   ", checked, total);
      std::fflush(stdout);
    }
    ++checked;
    try {
      loadConfig(r.base_path, r.overrides);
    } catch (const InputError& e) {
      clearProgress();
      throw InputError(plan.source + ": run " + r.id + ": " + e.what());
    }
  }
  clearProgress();
}

}  // namespace

// ------------------------------------------------------------------------------------ loading
SweepPlan loadSweep(const std::string& sweep_path, const std::atomic<bool>* stop, bool progress) {
  const Source src{sweep_path};
  const YAML::Node root = parseSweepFile(src);
  const std::vector<std::string> known = knownKeys();
  SweepPlan plan;
  plan.source = sweep_path;
  plan.name = readName(src, root);
  std::vector<SweepRuns::Base> bases = readBases(src, root);
  std::vector<Block> blocks = readBlocks(src, root, known);
  plan.columns = orderColumns(blocks);
  std::vector<std::string> fixed = readFixed(src, root, plan.columns, known);
  const std::vector<ExcludeRule> rules = readExcludeRules(src, root, plan.columns, blocks);
  plan.runs = SweepRuns(std::move(bases), std::move(blocks), plan.columns, std::move(fixed));
  // The count first: a cross product of a few short lists can be billions of runs.
  if (plan.runs.combinations() > kMaxSweepRuns)
    throw InputError(sweep_path + ": the cross product has more than " +
                     std::to_string(kMaxSweepRuns) +
                     " runs, the limit (before `exclude`); split it into several sweep files");
  if (!rules.empty())
    plan.runs.keepOnly([&](const SweepRuns::Combination& combination) {
      return std::none_of(rules.begin(), rules.end(),
                          [&](const ExcludeRule& r) { return r.matches(combination); });
    });
  if (plan.runs.empty())
    throw InputError(sweep_path + ": exclude: every combination is excluded: nothing to run");
  // Readable ids where they can be, made unique and short by a hash of the full id where not.
  if (const std::string twice = plan.runs.assignIds(); !twice.empty())
    throw InputError(sweep_path + ": the run " + twice +
                     " comes twice (groups overlap): drop it from one of them");
  checkRunConfigs(plan, stop, progress);
  return plan;
}

Shard parseShard(const std::string& text) {
  const std::string usage =
      "--shard '" + text + "': expected K/N with 1 <= K <= N, e.g. --shard 2/4";
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) throw InputError(usage);
  auto number = [&](const std::string& s) {
    if (s.empty() || s.size() > 9 || !std::all_of(s.begin(), s.end(), [](char c) {
          return std::isdigit(static_cast<unsigned char>(c));
        }))
      throw InputError(usage);
    return std::stoi(s);
  };
  Shard s{number(text.substr(0, slash)), number(text.substr(slash + 1))};
  if (s.count < 1) throw InputError("--shard '" + text + "': N must be at least 1");
  if (s.index < 1) throw InputError("--shard '" + text + "': K counts from 1");
  if (s.index > s.count)
    throw InputError("--shard '" + text +
                     "': K must not exceed N (expected K/N with 1 <= K <= N, e.g. --shard " +
                     std::to_string(s.count) + "/" + std::to_string(s.count) + ")");
  return s;
}

}  // namespace softpath::experiments
