// `softpath sweep`, the tables: results.csv, the OMPL benchmark log and sweep.json, rebuilt from
// every run directory (docs/sweeps.md).
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "core/Files.h"
#include "experiments/Sweep.h"
#include "experiments/SweepInternal.h"

namespace softpath::experiments {
namespace {

namespace fs = std::filesystem;
using namespace sweep_detail;

// ------------------------------------------------------------------------------------ tables
struct Row {
  std::string id, base;
  std::vector<std::pair<std::string, std::string>> parameters;
  std::optional<DoneMarker> done;
  std::optional<Json> result;
};

void flatten(const Json& j, const std::string& prefix,
             std::vector<std::pair<std::string, std::string>>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    const Json& v = it.value();
    if (prefix.empty() && it.key() == "config")
      continue;  // the swept keys have columns of their own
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

const std::string* lookup(const std::vector<std::pair<std::string, std::string>>& kv,
                          const std::string& key) {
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
  // Appended piece by piece: g++ 12 warns falsely (-Wrestrict) on `"," + string` inlined here.
  for (const auto& c : param_cols) out.append(",").append(csvCell(c));
  for (const auto& c : result_cols) out.append(",").append(csvCell(c));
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

std::string realText(const Json* v) {
  return v && v->is_number() ? realText(v->get<double>()) : std::string();
}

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
  for (char c : name)
    out +=
        std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_' ? c : '_';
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
  return (model.empty() ? std::string("unknown CPU") : model) + ", " + std::to_string(n) +
         " logical cores\n";
}

// The runs of a sweep as OMPL's benchmark log groups them: one planner per combination without its
// seed, whose runs are that combination's seeds and bases.
struct OmplPlanner {
  std::vector<std::pair<std::string, std::string>> combo;
  std::vector<const Row*> runs;
};
struct OmplRuns {
  std::vector<OmplPlanner> planners;
  // The values of the `stopped` enum: the known ones, any other a result names, then "error".
  std::vector<std::string> stops = {"goal",     "no_path",     "max_steps",
                                    "diverged", "interrupted", "max_wall"};
  double total_s = 0, time_limit = -1;
};

OmplRuns groupOmplRuns(const std::vector<Row>& rows) {
  OmplRuns g;
  for (const auto& r : rows) {
    if (!r.done) continue;  // still running, or interrupted: not a measurement
    g.total_s += r.done->wall_s;
    std::vector<std::pair<std::string, std::string>> combo;
    for (const auto& kv : r.parameters)
      if (kv.first != "seed") combo.push_back(kv);
    auto it = std::find_if(g.planners.begin(), g.planners.end(),
                           [&](const OmplPlanner& p) { return p.combo == combo; });
    if (it == g.planners.end()) it = g.planners.insert(g.planners.end(), OmplPlanner{combo, {}});
    it->runs.push_back(&r);
    if (r.result) {
      if (const Json* s = path(*r.result, {"stopped"});
          s && s->is_string() &&
          std::find(g.stops.begin(), g.stops.end(), s->get<std::string>()) == g.stops.end())
        g.stops.push_back(s->get<std::string>());
      if (const Json* w = path(*r.result, {"config", "simulation", "max_wall_s"});
          w && w->is_number())
        g.time_limit = std::max(g.time_limit, w->get<double>());
    }
  }
  g.stops.push_back("error");  // the run ended without a result (bad input, crash)
  return g;
}

void writeOmplHeader(std::ostringstream& out, const SweepPlan& plan, const std::vector<Row>& rows,
                     const OmplRuns& g, const std::string& started_at) {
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
  out << realText(g.time_limit) << " seconds per run\n";
  out << "-1 MB per run\n";
  bool uniform = !g.planners.empty();
  for (const auto& p : g.planners)
    uniform = uniform && p.runs.size() == g.planners.front().runs.size();
  if (uniform) out << g.planners.front().runs.size() << " runs per planner\n";
  out << realText(g.total_s) << " seconds spent to collect the data\n";
  out << "1 enum type\nstopped";
  for (const auto& s : g.stops) out << "|" << s;
  out << "\n" << g.planners.size() << " planners\n";
}

// The properties of each run, in the order omplRunValues gives them.
constexpr const char* kOmplRunProperties[] = {"time REAL",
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

std::vector<std::string> omplRunValues(const Row& r, const std::vector<std::string>& stops) {
  static const Json kNone;
  const Json& j = r.result ? *r.result : kNone;
  std::string stopped_index = std::to_string(stops.size() - 1);
  if (const Json* s = path(j, {"stopped"}); s && s->is_string())
    stopped_index = std::to_string(std::find(stops.begin(), stops.end(), s->get<std::string>()) -
                                   stops.begin());
  const Json* success = path(j, {"success"});
  const std::string* seed = lookup(r.parameters, "seed");
  return {
      realText(path(j, {"timing", "total_s"})),
      success && success->is_boolean() ? (success->get<bool>() ? "1" : "0") : "",
      stopped_index,
      seed ? *seed : intText(path(j, {"seed"})),
      std::to_string(r.done->exit_code),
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
}

std::string omplLog(const SweepPlan& plan, const std::vector<Row>& rows,
                    const std::string& started_at) {
  const OmplRuns g = groupOmplRuns(rows);
  std::ostringstream out;
  writeOmplHeader(out, plan, rows, g, started_at);
  std::set<std::string> names;
  for (const auto& p : g.planners) {
    std::string name = plannerName(p.combo);
    for (int k = 2; !names.insert(name).second; ++k)
      name = plannerName(p.combo) + "_" + std::to_string(k);
    out << name << "\n" << p.combo.size() << " common properties\n";
    for (const auto& [k, v] : p.combo) out << k << " = " << v << "\n";
    out << std::size(kOmplRunProperties) << " properties for each run\n";
    for (const char* prop : kOmplRunProperties) out << prop << "\n";
    out << p.runs.size() << " runs\n";
    for (const Row* r : p.runs) {
      for (const auto& v : omplRunValues(*r, g.stops)) out << v << "; ";
      out << "\n";
    }
    out << ".\n";
  }
  return out.str();
}

}  // namespace

int writeSweepTables(const SweepPlan& plan, const std::string& out_dir,
                     const std::string& started_at) {
  const fs::path out(out_dir);
  const std::vector<Row> rows = gatherRows(plan, out / "runs");
  const std::vector<std::string> param_cols = parameterColumns(plan, rows);
  core::writeFileAtomically((out / "results.csv").string(), resultsCsv(rows, param_cols));
  core::writeFileAtomically((out / "results.ompl.log").string(), omplLog(plan, rows, started_at));
  Json meta;
  meta["name"] = plan.name;
  meta["source"] = plan.source;
  meta["parameter_columns"] = param_cols;
  meta["rows"] = rows.size();
  core::writeFileAtomically((out / "sweep.json").string(), meta.dump(2) + "\n");
  return static_cast<int>(rows.size());
}

}  // namespace softpath::experiments
