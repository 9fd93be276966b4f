#include "experiments/Sweep.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>

#include "core/Error.h"
#include "experiments/ConfigLoader.h"
#include "experiments/SelfExecutable.h"

extern char** environ;

namespace softpath::experiments {
namespace {

namespace fs = std::filesystem;
using core::InputError;
using Json = nlohmann::ordered_json;

// ------------------------------------------------------------------------------ did you mean
std::string lastComponent(const std::string& key) {
  const std::size_t dot = key.rfind('.');
  std::string last = dot == std::string::npos ? key : key.substr(dot + 1);
  const std::size_t bracket = last.find('[');
  return bracket == std::string::npos ? last : last.substr(0, bracket);
}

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
const std::vector<std::string> kTopKeys = {"name", "base", "seeds", "parameters", "groups", "set", "exclude"};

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

// One block of swept keys: key -> the value texts, in file order.
using Block = std::vector<std::pair<std::string, std::vector<std::string>>>;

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
      if (std::find(texts.begin(), texts.end(), t) != texts.end()) src.fail(v, where + ": value '" + t + "' repeats");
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
  std::vector<std::pair<std::string, std::vector<std::string>>> match;  // every key must take one of its values
  bool matches(const std::vector<std::pair<std::string, std::string>>& combo) const {
    for (const auto& [key, values] : match) {
      auto it = std::find_if(combo.begin(), combo.end(), [&](const auto& kv) { return kv.first == key; });
      if (it == combo.end() || std::find(values.begin(), values.end(), it->second) == values.end()) return false;
    }
    return true;
  }
};

bool isFilenameChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-' || c == '=' || c == '+';
}

std::string sanitize(const std::string& s) {
  std::string out = s;
  for (auto& c : out)
    if (!isFilenameChar(c)) c = '_';
  return out;
}

std::string hashHex(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a: stable across builds and machines
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// Directory names stay well below the usual 255-byte limit, with room for the run's own files.
constexpr std::size_t kMaxIdLength = 160;

std::string shortenId(const std::string& id, const std::string& raw) {
  if (id.size() <= kMaxIdLength) return id;
  return id.substr(0, kMaxIdLength - 19) + "__" + hashHex(raw);
}

// ------------------------------------------------------------------------------------ files
std::optional<Json> readJson(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return std::nullopt;
  try {
    return Json::parse(in);
  } catch (const Json::exception&) {
    return std::nullopt;
  }
}

// A temporary name of this process's own, so that shards writing into one DIR do not clash.
void writeAtomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp" + std::to_string(getpid());
  {
    std::ofstream f(tmp, std::ios::binary);
    f << text;
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

std::string isoNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  localtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

// A run is complete when its process ended and its result is readable: rerunning the sweep
// into the same DIR skips it. Runs interrupted or crashed have no `done` or no result and run again.
struct DoneMarker {
  int exit_code = -1;
  double wall_s = 0;
};

std::optional<DoneMarker> readDone(const fs::path& dir) {
  const auto j = readJson(dir / "done");
  if (!j || !j->is_object() || !j->contains("exit_code") || !(*j)["exit_code"].is_number_integer()) return std::nullopt;
  DoneMarker d;
  d.exit_code = (*j)["exit_code"].get<int>();
  if (j->contains("wall_s") && (*j)["wall_s"].is_number()) d.wall_s = (*j)["wall_s"].get<double>();
  return d;
}

Json runMetadata(const SweepPlan& plan, const SweepRun& run) {
  Json j;
  j["sweep"] = plan.name;
  j["run_id"] = run.id;
  j["base"] = run.base;
  j["parameters"] = Json::array();
  for (const auto& [k, v] : run.parameters) j["parameters"].push_back({k, v});
  j["overrides"] = run.overrides;
  return j;
}

bool isComplete(const SweepPlan& plan, const SweepRun& run, const fs::path& dir) {
  const auto done = readDone(dir);
  if (!done || (done->exit_code != 0 && done->exit_code != 1)) return false;
  const auto result = readJson(dir / "result.json");
  if (!result || !result->is_object() || !result->contains("success")) return false;
  // Same run id but other fixed overrides (the `set` block was edited): the old result is stale.
  const auto meta = readJson(dir / "sweep_run.json");
  if (!meta) return false;
  const Json want = runMetadata(plan, run);
  return (*meta)["base"] == want["base"] && (*meta)["overrides"] == want["overrides"];
}

std::string lastLogLine(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  return last;
}

// ------------------------------------------------------------------------------------ tables
struct Row {
  std::string id, base;
  std::vector<std::pair<std::string, std::string>> parameters;
  std::optional<DoneMarker> done;
  std::optional<Json> result;
};

void flatten(const Json& j, const std::string& prefix, std::vector<std::pair<std::string, std::string>>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    const Json& v = it.value();
    if (prefix.empty() && it.key() == "config") continue;  // the swept keys have columns of their own
    if (v.is_object()) {
      flatten(v, key, out);
    } else if (v.is_array()) {
      continue;  // milestones, warnings, prune reasons: no single cell
    } else if (v.is_string()) {
      out.emplace_back(key, v.get<std::string>());
    } else if (v.is_null()) {
      out.emplace_back(key, "");
    } else {
      out.emplace_back(key, v.dump());
    }
  }
}

std::string csvCell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::vector<Row> gatherRows(const SweepPlan& plan, const fs::path& runs_dir) {
  std::vector<Row> rows;
  std::error_code ec;
  if (!fs::is_directory(runs_dir, ec)) return rows;
  for (const auto& entry : fs::directory_iterator(runs_dir, ec)) {
    if (!entry.is_directory()) continue;
    const auto meta = readJson(entry.path() / "sweep_run.json");
    if (!meta || !meta->is_object()) continue;  // not a run directory
    Row r;
    r.id = meta->value("run_id", entry.path().filename().string());
    r.base = meta->value("base", "");
    if (meta->contains("parameters") && (*meta)["parameters"].is_array())
      for (const auto& kv : (*meta)["parameters"])
        if (kv.is_array() && kv.size() == 2 && kv[0].is_string() && kv[1].is_string())
          r.parameters.emplace_back(kv[0].get<std::string>(), kv[1].get<std::string>());
    r.done = readDone(entry.path());
    r.result = readJson(entry.path() / "result.json");
    if (r.result && !r.result->is_object()) r.result.reset();
    rows.push_back(std::move(r));
  }
  // The plan's own runs in sweep order (so shards merged into one DIR give the unsharded table),
  // then runs of other sweeps into the same DIR by id.
  std::map<std::string, std::size_t> order;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) order[plan.runs[i].id] = i;
  auto rank = [&](const Row& r) {
    auto it = order.find(r.id);
    return it == order.end() ? plan.runs.size() : it->second;
  };
  std::sort(rows.begin(), rows.end(), [&](const Row& a, const Row& b) {
    const std::size_t ra = rank(a), rb = rank(b);
    return ra != rb ? ra < rb : a.id < b.id;
  });
  return rows;
}

const std::string* lookup(const std::vector<std::pair<std::string, std::string>>& kv, const std::string& key) {
  for (const auto& [k, v] : kv)
    if (k == key) return &v;
  return nullptr;
}

std::vector<std::string> parameterColumns(const SweepPlan& plan, const std::vector<Row>& rows) {
  std::vector<std::string> cols = plan.columns;
  for (const auto& r : rows)
    for (const auto& [k, v] : r.parameters)
      if (std::find(cols.begin(), cols.end(), k) == cols.end()) cols.push_back(k);
  return cols;
}

std::string resultsCsv(const std::vector<Row>& rows, const std::vector<std::string>& param_cols) {
  std::vector<std::vector<std::pair<std::string, std::string>>> flat(rows.size());
  std::vector<std::string> result_cols;
  std::set<std::string> seen(param_cols.begin(), param_cols.end());
  seen.insert({"run_id", "base", "exit_code"});
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].result) flatten(*rows[i].result, "", flat[i]);
    for (const auto& [k, v] : flat[i])
      if (seen.insert(k).second) result_cols.push_back(k);
  }
  std::string out = "run_id,base";
  for (const auto& c : param_cols) out += "," + csvCell(c);
  for (const auto& c : result_cols) out += "," + csvCell(c);
  out += ",exit_code\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    out += csvCell(r.id) + "," + csvCell(r.base);
    for (const auto& c : param_cols) {
      out += ',';
      if (const std::string* v = lookup(r.parameters, c)) out += csvCell(*v);
    }
    for (const auto& c : result_cols) {
      out += ',';
      if (const std::string* v = lookup(flat[i], c)) out += csvCell(*v);
    }
    out += ',';
    if (r.done) out += std::to_string(r.done->exit_code);
    out += '\n';
  }
  return out;
}

// ------------------------------------------------------------------------- OMPL benchmark log
const Json* path(const Json& j, std::initializer_list<const char*> keys) {
  const Json* p = &j;
  for (const char* k : keys) {
    if (!p->is_object() || !p->contains(k)) return nullptr;
    p = &(*p)[k];
  }
  return p;
}

std::string realText(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return "inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

std::string realText(const Json* v) { return v && v->is_number() ? realText(v->get<double>()) : std::string(); }

std::string intText(const Json* v) {
  if (!v || !v->is_number()) return "";
  return std::to_string(static_cast<long long>(std::llround(v->get<double>())));
}

bool isNumber(const std::string& s) {
  if (s.empty()) return false;
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return end && *end == '\0';
}

// "softpath_implicit_euler_cholmod_dt0.0025": string values as they are, numbers after their key.
std::string plannerName(const std::vector<std::pair<std::string, std::string>>& combo) {
  std::string name = "softpath";
  for (const auto& [k, v] : combo) name += "_" + (isNumber(v) ? lastComponent(k) + v : v);
  std::string out;
  for (char c : name) out += std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_' ? c : '_';
  return out;
}

std::string hostName() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0 || !buf[0]) return "UNKNOWN";
  std::string h = buf;
  for (auto& c : h)
    if (std::isspace(static_cast<unsigned char>(c))) c = '_';
  return h;
}

std::string cpuInfo() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model;
  int n = 0;
  while (std::getline(in, line)) {
    if (line.rfind("processor", 0) == 0) ++n;
    if (model.empty() && line.rfind("model name", 0) == 0) model = line.substr(line.find(':') + 2);
  }
  return (model.empty() ? std::string("unknown CPU") : model) + ", " + std::to_string(n) + " logical cores\n";
}

std::string omplLog(const SweepPlan& plan, const std::vector<Row>& rows, const std::string& started_at) {
  // One planner per combination without its seed; its runs are that combination's seeds and bases.
  struct Planner {
    std::vector<std::pair<std::string, std::string>> combo;
    std::vector<const Row*> runs;
  };
  std::vector<Planner> planners;
  std::vector<std::string> stops = {"goal", "no_path", "max_steps", "diverged", "interrupted", "max_wall"};
  double total_s = 0, time_limit = -1;
  for (const auto& r : rows) {
    if (!r.done) continue;  // still running, or interrupted: not a measurement
    total_s += r.done->wall_s;
    std::vector<std::pair<std::string, std::string>> combo;
    for (const auto& kv : r.parameters)
      if (kv.first != "seed") combo.push_back(kv);
    auto it = std::find_if(planners.begin(), planners.end(), [&](const Planner& p) { return p.combo == combo; });
    if (it == planners.end()) it = planners.insert(planners.end(), Planner{combo, {}});
    it->runs.push_back(&r);
    if (r.result) {
      if (const Json* s = path(*r.result, {"stopped"});
          s && s->is_string() && std::find(stops.begin(), stops.end(), s->get<std::string>()) == stops.end())
        stops.push_back(s->get<std::string>());
      if (const Json* w = path(*r.result, {"config", "simulation", "max_wall_s"}); w && w->is_number())
        time_limit = std::max(time_limit, w->get<double>());
    }
  }
  stops.push_back("error");  // the run ended without a result (bad input, crash)

  std::ostringstream out;
  out << "softpath version " << SOFTPATH_VERSION << "\n";
  out << "Experiment " << plan.name << "\n";
  out << "Running on " << hostName() << "\n";
  out << "Starting at " << started_at << "\n";
  out << "<<<|\n";
  out << "softpath sweep " << plan.source << "\n";
  out << "swept keys:";
  for (const auto& c : plan.columns) out << " " << c;
  out << "\n" << rows.size() << " run directories\n";
  out << "|>>>\n";
  out << "<<<|\n" << cpuInfo() << "|>>>\n";
  out << "0 is the random seed\n";  // each run has its own: the `seed` property
  out << realText(time_limit) << " seconds per run\n";
  out << "-1 MB per run\n";
  bool uniform = !planners.empty();
  for (const auto& p : planners) uniform = uniform && p.runs.size() == planners.front().runs.size();
  if (uniform) out << planners.front().runs.size() << " runs per planner\n";
  out << realText(total_s) << " seconds spent to collect the data\n";
  out << "1 enum type\nstopped";
  for (const auto& s : stops) out << "|" << s;
  out << "\n" << planners.size() << " planners\n";

  std::set<std::string> names;
  for (const auto& p : planners) {
    std::string name = plannerName(p.combo);
    for (int k = 2; !names.insert(name).second; ++k) name = plannerName(p.combo) + "_" + std::to_string(k);
    out << name << "\n" << p.combo.size() << " common properties\n";
    for (const auto& [k, v] : p.combo) out << k << " = " << v << "\n";
    const char* props[] = {"time REAL",
                           "solved BOOLEAN",
                           "stopped ENUM",
                           "seed INTEGER",
                           "exit_code INTEGER",
                           "simulation_time REAL",
                           "simulated_time REAL",
                           "steps INTEGER",
                           "mean_step_time REAL",
                           "replans INTEGER",
                           "path_length REAL",
                           "max_volume_error REAL",
                           "max_penetration REAL",
                           "max_strain REAL",
                           "final_goal_distance REAL"};
    out << std::size(props) << " properties for each run\n";
    for (const char* prop : props) out << prop << "\n";
    out << p.runs.size() << " runs\n";
    for (const Row* r : p.runs) {
      static const Json kNone;
      const Json& j = r->result ? *r->result : kNone;
      std::string stopped_index = std::to_string(stops.size() - 1);
      if (const Json* s = path(j, {"stopped"}); s && s->is_string())
        stopped_index = std::to_string(std::find(stops.begin(), stops.end(), s->get<std::string>()) - stops.begin());
      const Json* success = path(j, {"success"});
      const std::string* seed = lookup(r->parameters, "seed");
      const std::vector<std::string> values = {
          realText(path(j, {"timing", "total_s"})),
          success && success->is_boolean() ? (success->get<bool>() ? "1" : "0") : "",
          stopped_index,
          seed ? *seed : intText(path(j, {"seed"})),
          std::to_string(r->done->exit_code),
          realText(path(j, {"timing", "simulation_s"})),
          realText(path(j, {"physics", "simulated_time"})),
          intText(path(j, {"timing", "steps"})),
          realText(path(j, {"timing", "mean_step_s"})),
          intText(path(j, {"path", "replans"})),
          realText(path(j, {"path", "length"})),
          realText(path(j, {"physics", "max_volume_error"})),
          realText(path(j, {"physics", "max_penetration"})),
          realText(path(j, {"physics", "max_strain"})),
          realText(path(j, {"physics", "final_goal_distance"})),
      };
      for (const auto& v : values) out << v << "; ";
      out << "\n";
    }
    out << ".\n";
  }
  return out.str();
}

// ------------------------------------------------------------------------------------ processes
struct Running {
  std::size_t run = 0;
  std::chrono::steady_clock::time_point start;
};

// The binary each run starts: this one.
std::string runExecutable() {
  const std::string exe = selfExecutable();
  if (exe.empty()) throw std::runtime_error("cannot find the softpath executable (/proc/self/exe)");
  return exe;
}

pid_t spawnRun(const std::string& exe, const SweepPlan& plan, const SweepRun& run, const fs::path& dir) {
  fs::remove_all(dir);  // a stale, incomplete attempt: start clean
  fs::create_directories(dir);
  writeAtomically(dir / "sweep_run.json", runMetadata(plan, run).dump(2) + "\n");
  std::vector<std::string> args = {exe, "run", run.base_path, "--out", dir.string(), "--quiet"};
  for (const auto& o : run.overrides) {
    args.push_back("--set");
    args.push_back(o);
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  const std::string log = (dir / "run.log").string();
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  // The run starts with SIGINT and SIGTERM blocked and unblocks them once it catches them
  // (experiments/main.cpp): a SIGTERM from an interrupted sweep that comes while the run is still
  // starting stays pending and ends the run with its output, instead of killing it.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t stop;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  posix_spawnattr_setsigmask(&attr, &stop);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, exe.c_str(), &fa, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    std::ofstream(log, std::ios::app) << "cannot start " << exe << ": " << std::strerror(rc) << "\n";
    return -1;
  }
  return pid;
}

}  // namespace

// ------------------------------------------------------------------------------------ loading
SweepPlan loadSweep(const std::string& sweep_path) {
  Source src{sweep_path};
  std::error_code ec;
  if (!fs::is_regular_file(sweep_path, ec)) throw InputError(sweep_path + ": sweep file not found");
  YAML::Node root;
  try {
    root = YAML::LoadFile(sweep_path);
  } catch (const YAML::Exception& e) {
    const std::string line = e.mark.is_null() ? "" : ":" + std::to_string(e.mark.line + 1);
    throw InputError(sweep_path + line + ": malformed YAML: " + e.msg);
  }
  if (!root.IsMap())
    throw InputError(sweep_path + ": a sweep file is a map with `base` and `parameters` (docs/sweeps.md)");
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (std::find(kTopKeys.begin(), kTopKeys.end(), key) == kTopKeys.end()) {
      const auto guess = didYouMean(key, kTopKeys);
      src.fail(it->first, "unknown key '" + key + "'" + (guess ? " (did you mean '" + *guess + "'?)" : "") +
                              " (a sweep file has: name, base, seeds, parameters, groups, set, exclude)");
    }
  }
  const fs::path dir = fs::absolute(fs::path(sweep_path)).parent_path();
  const std::vector<std::string> known = knownKeys();

  SweepPlan plan;
  plan.source = sweep_path;
  plan.name = fs::path(sweep_path).stem().string();
  if (root["name"]) {
    if (!root["name"].IsScalar() || root["name"].Scalar().empty()) src.fail(root["name"], "name: must be a word");
    plan.name = root["name"].Scalar();
    for (char c : plan.name)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
        src.fail(root["name"], "name: '" + plan.name + "' may hold only letters, digits, '_', '-' and '.'");
    if (plan.name == "." || plan.name == "..") src.fail(root["name"], "name: '" + plan.name + "' is not a name");
  }

  // Base configs, relative to the sweep file.
  const YAML::Node base = root["base"];
  if (!base) throw InputError(sweep_path + ": base: required (the config files to sweep over)");
  std::vector<YAML::Node> base_nodes;
  if (base.IsScalar())
    base_nodes.push_back(base);
  else if (base.IsSequence())
    for (const auto& b : base) base_nodes.push_back(b);
  else
    src.fail(base, "base: must be a config file or a list of them");
  if (base_nodes.empty()) src.fail(base, "base: empty list: it would drop every run");
  struct Base {
    std::string written, abs, stem;
  };
  std::vector<Base> bases;
  for (const auto& b : base_nodes) {
    if (!b.IsScalar() || b.Scalar().empty()) src.fail(b, "base: every entry must be a config file path");
    const fs::path p = fs::path(b.Scalar()).is_absolute() ? fs::path(b.Scalar()) : dir / b.Scalar();
    if (!fs::is_regular_file(p, ec))
      src.fail(b, "base: config '" + b.Scalar() + "' not found (looked for " + p.lexically_normal().string() + ")");
    Base entry{b.Scalar(), p.lexically_normal().string(), p.stem().string()};
    for (const auto& other : bases)
      if (other.stem == entry.stem)
        src.fail(b, "base: '" + entry.written + "' and '" + other.written + "' share the name '" + entry.stem +
                        "', which starts their run ids: rename one");
    bases.push_back(entry);
  }

  // Swept keys: `parameters` for every run, each of `groups` crossed with them separately.
  Block common;
  if (root["parameters"]) common = readBlock(src, root["parameters"], "parameters", known);
  std::vector<Block> blocks;
  if (const YAML::Node groups = root["groups"]) {
    if (!groups.IsSequence()) src.fail(groups, "groups: must be a list of maps of config keys to lists of values");
    if (groups.size() == 0) src.fail(groups, "groups: empty list: it would drop every run");
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const std::string section = "groups[" + std::to_string(g) + "]";
      Block group = readBlock(src, groups[g], section, known);
      for (auto it = groups[g].begin(); it != groups[g].end(); ++it)
        if (hasKey(common, it->first.Scalar()))
          src.fail(it->first, section + "." + it->first.Scalar() + ": already swept under `parameters`");
      // The group's keys pick the method, so they lead; the shared parameters vary inside it.
      group.insert(group.end(), common.begin(), common.end());
      blocks.push_back(std::move(group));
    }
  } else {
    blocks.push_back(common);
  }
  if (const YAML::Node seeds = root["seeds"]) {
    if (!seeds.IsSequence()) src.fail(seeds, "seeds: must be a list of non-negative integers");
    if (seeds.size() == 0) src.fail(seeds, "seeds: empty list: it would drop every run");
    for (const auto& b : blocks)
      if (hasKey(b, "seed")) src.fail(seeds, "seeds: `seed` is swept under parameters too: give it once");
    std::vector<std::string> texts;
    for (const auto& s : seeds) {
      long long v = -1;
      try {
        v = s.as<long long>();
      } catch (const YAML::Exception&) {
      }
      if (!s.IsScalar() || v < 0) src.fail(s, "seeds: '" + valueText(s) + "' is not a non-negative integer");
      const std::string t = std::to_string(v);
      if (std::find(texts.begin(), texts.end(), t) != texts.end()) src.fail(s, "seeds: " + t + " repeats");
      texts.push_back(t);
    }
    for (auto& b : blocks) b.emplace_back("seed", texts);
  }
  // Columns in file order: a key first seen in a later group goes right after the key before it
  // there, so that `integrator, linear_solver, dt` stays in that order beside a group without a solver.
  for (const auto& b : blocks)
    for (std::size_t j = 0; j < b.size(); ++j) {
      auto& cols = plan.columns;
      if (std::find(cols.begin(), cols.end(), b[j].first) != cols.end()) continue;
      auto at = j == 0 ? cols.end() : std::find(cols.begin(), cols.end(), b[j - 1].first) + 1;
      cols.insert(at, b[j].first);
    }
  // Seeds vary fastest in the run order but are listed last among the columns either way.
  if (auto it = std::find(plan.columns.begin(), plan.columns.end(), "seed"); it != plan.columns.end()) {
    plan.columns.erase(it);
    plan.columns.push_back("seed");
  }

  // Fixed overrides.
  std::vector<std::string> fixed;
  if (const YAML::Node set = root["set"]) {
    if (!set.IsMap()) src.fail(set, "set: must be a map of config keys to values");
    for (auto it = set.begin(); it != set.end(); ++it) {
      const std::string key = it->first.Scalar();
      checkConfigKey(src, it->first, "set", known);
      if (std::find(plan.columns.begin(), plan.columns.end(), key) != plan.columns.end())
        src.fail(it->first, "set." + key + ": also swept: give it in one place");
      fixed.push_back(key + "=" + valueText(it->second));
    }
  }

  // Exclusion rules: a combination that matches every key of a rule is dropped.
  std::vector<ExcludeRule> rules;
  if (const YAML::Node exclude = root["exclude"]) {
    if (!exclude.IsSequence())
      src.fail(exclude, "exclude: must be a list of rules such as {simulation.integrator: explicit}");
    for (std::size_t r = 0; r < exclude.size(); ++r) {
      const YAML::Node rule = exclude[r];
      const std::string section = "exclude[" + std::to_string(r) + "]";
      if (!rule.IsMap() || rule.size() == 0)
        src.fail(rule, section + ": must be a map of swept keys to a value or a list of values");
      ExcludeRule er;
      for (auto it = rule.begin(); it != rule.end(); ++it) {
        const std::string key = it->first.Scalar();
        if (std::find(plan.columns.begin(), plan.columns.end(), key) == plan.columns.end()) {
          const auto guess = didYouMean(key, plan.columns);
          src.fail(it->first,
                   section + "." + key + ": not a swept key" + (guess ? " (did you mean '" + *guess + "'?)" : ""));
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
        if (values.empty()) src.fail(it->first, section + "." + key + ": empty list: the rule would match nothing");
        for (const auto& v : values)
          if (!swept.count(v))
            src.fail(it->first, section + "." + key + ": '" + v + "' is not one of the swept values");
        er.match.emplace_back(key, values);
      }
      rules.push_back(std::move(er));
    }
  }

  // Expand: per base, per block, the cross product in file order with the last key fastest.
  std::set<std::string> raw_ids;
  for (const auto& b : bases) {
    for (const auto& block : blocks) {
      std::vector<std::size_t> idx(block.size(), 0);
      for (bool more = true; more;) {
        std::vector<std::pair<std::string, std::string>> combo;
        for (const auto& col : plan.columns)
          for (std::size_t k = 0; k < block.size(); ++k)
            if (block[k].first == col) combo.emplace_back(col, block[k].second[idx[k]]);
        if (std::none_of(rules.begin(), rules.end(), [&](const ExcludeRule& r) { return r.matches(combo); })) {
          SweepRun run;
          run.base = b.written;
          run.base_path = b.abs;
          run.parameters = combo;
          run.overrides = fixed;
          std::string raw = b.stem;
          for (const auto& [k, v] : combo) {
            run.overrides.push_back(k + "=" + v);
            raw += "__" + k + "=" + v;
          }
          if (!raw_ids.insert(raw).second)
            throw InputError(sweep_path + ": the run " + raw +
                             " comes twice (groups overlap): drop it from one of them");
          run.id = raw;
          plan.runs.push_back(std::move(run));
        }
        // Odometer: the last key varies fastest.
        more = false;
        for (std::size_t k = block.size(); k-- > 0;) {
          if (++idx[k] < block[k].second.size()) {
            more = true;
            break;
          }
          idx[k] = 0;
        }
      }
    }
  }
  if (plan.runs.empty()) throw InputError(sweep_path + ": exclude: every combination is excluded: nothing to run");

  // Readable ids where they can be, made unique and short by a hash of the full id where not.
  std::vector<std::string> raw(plan.runs.size());
  std::map<std::string, int> uses;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    raw[i] = plan.runs[i].id;
    plan.runs[i].id = shortenId(sanitize(raw[i]), raw[i]);
    ++uses[plan.runs[i].id];
  }
  for (std::size_t i = 0; i < plan.runs.size(); ++i)
    if (uses[plan.runs[i].id] > 1) {
      const std::string s = sanitize(raw[i]);
      plan.runs[i].id = s.substr(0, std::min(s.size(), kMaxIdLength - 19)) + "__" + hashHex(raw[i]);
    }

  // Every run's config, in-process: a bad combination stops the sweep before anything runs.
  for (const auto& r : plan.runs) {
    try {
      loadConfig(r.base_path, r.overrides);
    } catch (const InputError& e) {
      throw InputError(sweep_path + ": run " + r.id + ": " + e.what());
    }
  }
  return plan;
}

Shard parseShard(const std::string& text) {
  const std::string usage = "--shard '" + text + "': expected K/N with 1 <= K <= N, e.g. --shard 2/4";
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) throw InputError(usage);
  auto number = [&](const std::string& s) {
    if (s.empty() || s.size() > 9 ||
        !std::all_of(s.begin(), s.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
      throw InputError(usage);
    return std::stoi(s);
  };
  Shard s{number(text.substr(0, slash)), number(text.substr(slash + 1))};
  if (s.count < 1) throw InputError("--shard '" + text + "': N must be at least 1");
  if (s.index < 1) throw InputError("--shard '" + text + "': K counts from 1");
  if (s.index > s.count)
    throw InputError("--shard '" + text + "': K must not exceed N (expected K/N with 1 <= K <= N, e.g. --shard " +
                     std::to_string(s.count) + "/" + std::to_string(s.count) + ")");
  return s;
}

// ------------------------------------------------------------------------------------ tables
int writeSweepTables(const SweepPlan& plan, const std::string& out_dir, const std::string& started_at) {
  const fs::path out(out_dir);
  const std::vector<Row> rows = gatherRows(plan, out / "runs");
  const std::vector<std::string> param_cols = parameterColumns(plan, rows);
  writeAtomically(out / "results.csv", resultsCsv(rows, param_cols));
  writeAtomically(out / "results.ompl.log", omplLog(plan, rows, started_at));
  Json meta;
  meta["name"] = plan.name;
  meta["source"] = plan.source;
  meta["parameter_columns"] = param_cols;
  meta["rows"] = rows.size();
  writeAtomically(out / "sweep.json", meta.dump(2) + "\n");
  return static_cast<int>(rows.size());
}

SweepRunState sweepRunState(const SweepPlan& plan, const SweepRun& run, const std::string& out_dir) {
  const fs::path dir = fs::path(out_dir) / "runs" / run.id;
  SweepRunState s;
  std::error_code ec;
  s.started = fs::is_regular_file(dir / "sweep_run.json", ec);
  if (const auto done = readDone(dir)) s.exit_code = done->exit_code;
  s.complete = isComplete(plan, run, dir);
  s.log_tail = lastLogLine(dir / "run.log");
  return s;
}

// ------------------------------------------------------------------------------------ running
SweepSummary runSweep(const SweepPlan& plan, const SweepOptions& options) {
  if (options.jobs < 1) throw InputError("--jobs " + std::to_string(options.jobs) + ": must be at least 1");
  if (options.shard.count < 1 || options.shard.index < 1 || options.shard.index > options.shard.count)
    throw InputError("--shard: K must be in 1..N");
  const std::string exe = options.executable.empty() ? runExecutable() : options.executable;
  const fs::path out = options.out_dir.empty() ? fs::path("out") / plan.name : fs::path(options.out_dir);
  const fs::path runs_dir = out / "runs";
  std::error_code ec;
  fs::create_directories(runs_dir, ec);
  if (ec) throw InputError(out.string() + ": cannot create the output directory: " + ec.message());
  const std::string started_at = isoNow();

  SweepSummary sum;
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    if (static_cast<int>(i % static_cast<std::size_t>(options.shard.count)) != options.shard.index - 1) continue;
    ++sum.total;
    const fs::path dir = runs_dir / plan.runs[i].id;
    if (isComplete(plan, plan.runs[i], dir)) {
      ++sum.skipped;
      (readDone(dir)->exit_code == 0 ? sum.succeeded : sum.failed)++;
    } else {
      todo.push_back(i);
    }
  }

  auto interrupted = [&] { return options.interrupt && options.interrupt->load(); };
  auto progress = [&](int running) {
    if (!options.progress) return;
    std::printf("\r\033[K%s: %d/%d runs done, %d running, %d failed honestly, %d errors", plan.name.c_str(),
                sum.executed + sum.skipped, sum.total, running, sum.failed, sum.errors);
    std::fflush(stdout);
  };
  auto report = [&](const std::string& msg) {
    if (options.progress) std::printf("\r\033[K");
    std::fprintf(stderr, "%s\n", msg.c_str());
  };

  std::map<pid_t, Running> running;
  std::size_t next = 0;
  bool stopping = false;
  int incomplete = 0;
  progress(0);
  while (true) {
    if (interrupted() && !stopping) {
      stopping = true;
      for (const auto& [pid, r] : running) kill(pid, SIGTERM);  // ends the run cleanly, with what it has
    }
    while (!stopping && running.size() < static_cast<std::size_t>(options.jobs) && next < todo.size()) {
      const std::size_t i = todo[next++];
      const pid_t pid = spawnRun(exe, plan, plan.runs[i], runs_dir / plan.runs[i].id);
      if (pid < 0) {
        ++sum.executed;
        ++sum.errors;
        sum.error_runs.push_back(plan.runs[i].id);
        writeAtomically(runs_dir / plan.runs[i].id / "done", "{\"exit_code\": 127, \"wall_s\": 0}\n");
        report("run " + plan.runs[i].id + ": cannot start " + exe);
        continue;
      }
      running[pid] = Running{i, std::chrono::steady_clock::now()};
      progress(static_cast<int>(running.size()));
    }
    if (running.empty()) break;
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;  // a signal: the loop head sees the interrupt
      break;                         // no children left (ECHILD)
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;
    const SweepRun& run = plan.runs[it->second.run];
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.start).count();
    running.erase(it);
    const fs::path dir = runs_dir / run.id;
    int code = 0;
    std::string how;
    if (WIFEXITED(status)) {
      code = WEXITSTATUS(status);
      how = "exit code " + std::to_string(code);
    } else {
      const int sig = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
      code = 128 + sig;  // the shell's convention
      how = std::string("killed by signal ") + std::to_string(sig) + " (" + strsignal(sig) + ")";
    }
    // After an interrupt a run that stopped early is not a measurement: no `done`, so it runs again.
    if (stopping) {
      const auto result = readJson(dir / "result.json");
      const bool whole =
          (code == 0 || code == 1) && result && result->is_object() && result->value("stopped", "") != "interrupted";
      if (!whole) {
        ++incomplete;
        continue;
      }
    }
    Json done;
    done["exit_code"] = code;
    done["wall_s"] = wall;
    writeAtomically(dir / "done", done.dump() + "\n");
    ++sum.executed;
    if (code == 0) {
      ++sum.succeeded;
    } else if (code == 1) {
      ++sum.failed;
    } else {
      ++sum.errors;
      sum.error_runs.push_back(run.id);
      const std::string last = lastLogLine(dir / "run.log");
      report("run " + run.id + ": " + how + " (" + (dir / "run.log").string() + ")" +
             (last.empty() ? "" : ": " + last));
    }
    progress(static_cast<int>(running.size()));
  }
  incomplete += static_cast<int>(todo.size() - next);
  if (options.progress) std::printf("\r\033[K");

  sum.rows = writeSweepTables(plan, out.string(), started_at);
  sum.exit_code = sum.errors > 0 || (stopping && incomplete > 0) ? 1 : 0;
  std::ostringstream line;
  line << "sweep " << plan.name << ": " << sum.total << " runs";
  if (options.shard.count > 1)
    line << " in shard " << options.shard.index << "/" << options.shard.count << " of " << plan.runs.size();
  line << ", " << sum.executed << " executed, " << sum.skipped << " skipped as complete";
  if (stopping) line << ", " << incomplete << " left by the interrupt";
  line << ": " << sum.succeeded << " reached the goal, " << sum.failed << " failed honestly, " << sum.errors
       << " errors";
  line << " -> " << (out / "results.csv").string() << " (" << sum.rows << " rows)";
  sum.line = line.str();
  return sum;
}

}  // namespace softpath::experiments
