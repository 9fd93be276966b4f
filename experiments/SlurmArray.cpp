#include "experiments/SlurmArray.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <sstream>

#include "core/Error.h"
#include "core/Files.h"
#include "core/Stopwatch.h"
#include "experiments/Process.h"
#include "experiments/SelfExecutable.h"

namespace softpath::experiments {
namespace {

namespace fs = std::filesystem;
using core::InputError;
using Json = nlohmann::ordered_json;

// A word for the shell: single quotes, with each ' written as '\''.
std::string shellQuote(const std::string& s) {
  if (!s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || std::strchr("/._-+=:,@%", c);
      }))
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// The program's full path through PATH, or empty.
std::string findOnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const fs::path p = (dir.empty() ? fs::current_path() : fs::path(dir)) / program;
    std::error_code ec;
    if (fs::is_regular_file(p, ec) && access(p.c_str(), X_OK) == 0) return p.string();
  }
  return "";
}

struct Captured {
  int code = -1;       // exit code; -1 killed or not started
  std::string output;  // stdout and stderr
};

// Runs a program found through PATH with stdin from /dev/null and collects what it prints.
Captured capture(const std::vector<std::string>& args) {
  Captured c;
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  SpawnSpec spec;
  spec.argv = args;
  spec.search_path = true;
  spec.output_fd = fds[1];
  int rc = 0;
  const pid_t pid = spawnProcess(spec, &rc);
  close(fds[1]);
  if (pid < 0) {
    close(fds[0]);
    c.output = args[0] + ": " + std::strerror(rc);
    return c;
  }
  char buf[4096];
  for (;;) {
    const ssize_t n = read(fds[0], buf, sizeof buf);
    if (n > 0) {
      c.output.append(buf, static_cast<std::size_t>(n));
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      break;
    }
  }
  close(fds[0]);
  const int status = waitForProcess(pid);
  c.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return c;
}

std::string trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

std::string lastLine(const fs::path& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line))
    if (!trim(line).empty()) last = trim(line);
  return last;
}

// The Slurm files go into the user's output directory: a failure to write is theirs to fix.
void writeFileAtomically(const fs::path& path, const std::string& text) {
  try {
    core::writeFileAtomically(path.string(), text);
  } catch (const std::runtime_error&) {
    throw InputError(path.string() + ": cannot write");
  }
}

// Slurm's time formats: minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS, or no limit.
bool isSlurmTime(const std::string& t) {
  static const std::regex re(
      R"(\d+|\d+:\d+|\d+:\d+:\d+|\d+-\d+|\d+-\d+:\d+|\d+-\d+:\d+:\d+|UNLIMITED|INFINITE)",
      std::regex::icase);
  return std::regex_match(t, re);
}

bool isPartitionList(const std::string& p) {
  return !p.empty() && std::all_of(p.begin(), p.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' ||
           c == ',';
  });
}

int shardOf(std::size_t run, int shards) {
  return static_cast<int>(run % static_cast<std::size_t>(shards)) + 1;
}

fs::path arrayRecord(const fs::path& out) { return out / "slurm" / "array.json"; }

std::optional<Json> readRecord(const fs::path& out) {
  std::ifstream in(arrayRecord(out));
  if (!in) return std::nullopt;
  try {
    Json j = Json::parse(in);
    if (j.is_object()) return j;
  } catch (const Json::exception&) {}
  return std::nullopt;
}

// Array tasks of an earlier submission into the same DIR that Slurm still has queued or running.
std::vector<std::string> activeTasks(const std::string& job_id) {
  if (job_id.empty() || findOnPath("squeue").empty()) return {};
  const Captured q = capture({"squeue", "-h", "-r", "-j", job_id, "-o", "%K %T"});
  if (q.code != 0) return {};  // the job is gone (invalid job id), or no controller to ask
  std::vector<std::string> tasks;
  std::stringstream lines(q.output);
  for (std::string line; std::getline(lines, line);)
    if (!trim(line).empty()) tasks.push_back(trim(line));
  return tasks;
}

// "1 running, 2 pending, 3 pending": squeue's "%K %T" lines in task order.
std::string describeTasks(std::vector<std::string> active) {
  const auto task = [](const std::string& line) { return std::atol(line.c_str()); };
  std::stable_sort(active.begin(), active.end(),
                   [&](const std::string& a, const std::string& b) { return task(a) < task(b); });
  std::string list;
  for (std::string t : active) {
    std::transform(t.begin(), t.end(), t.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    list += (list.empty() ? "" : ", ") + t;
  }
  return list;
}

std::string joinInts(const std::vector<int>& v, const std::string& sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + std::to_string(v[i]);
  return s;
}

int defaultShards(const SweepPlan& plan) {
  return static_cast<int>(
      std::min<std::size_t>(plan.runs.size(), static_cast<std::size_t>(kMaxDefaultShards)));
}

// ------------------------------------------------------------------------------------ merging
struct ShardReport {
  int runs = 0, complete = 0;
  std::vector<std::string> missing;  // not run, still running, or stopped early
  std::vector<std::string> failed;   // exit code 2, a crash: with why
};

struct MergeTally {
  std::vector<ShardReport> shards;
  int complete = 0, succeeded = 0, failed_honestly = 0, missing = 0, errors = 0;
};

// Every run of the plan as a rerun into `out` would judge it, counted per shard.
MergeTally tallyShards(const SweepPlan& plan, const fs::path& out, int shards) {
  MergeTally t;
  t.shards.resize(static_cast<std::size_t>(shards));
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    const SweepRun run = plan.runs[i];
    ShardReport& r = t.shards[static_cast<std::size_t>(shardOf(i, shards) - 1)];
    ++r.runs;
    const SweepRunState s = sweepRunState(plan, run, out.string());
    if (s.complete) {
      ++r.complete;
      ++t.complete;
      (s.exit_code == 0 ? t.succeeded : t.failed_honestly)++;
    } else if (s.exit_code >= 0 && s.exit_code != 0 && s.exit_code != 1) {
      ++t.errors;
      const fs::path log = out / "runs" / run.id / "run.log";
      r.failed.push_back(run.id + " exited " + std::to_string(s.exit_code) +
                         (s.exit_code > 128
                              ? " (killed by signal " + std::to_string(s.exit_code - 128) + ")"
                              : "") +
                         " (" + log.string() + ")" + (s.log_tail.empty() ? "" : ": " + s.log_tail));
    } else {
      ++t.missing;
      r.missing.push_back(run.id + (s.started
                                        ? (s.exit_code < 0 ? " (started, not finished)"
                                                           : " (stale: the sweep's `set` changed)")
                                        : ""));
    }
  }
  return t;
}

// The shards with missing or failed runs, each reported on stderr with its array task's log.
std::vector<int> reportIncompleteShards(const MergeTally& t, const fs::path& out, int shards) {
  std::vector<int> incomplete;
  for (int k = 1; k <= shards; ++k) {
    const ShardReport& r = t.shards[static_cast<std::size_t>(k - 1)];
    if (r.missing.empty() && r.failed.empty()) continue;
    incomplete.push_back(k);
    std::fprintf(stderr, "shard %d/%d: %d of %d runs complete, %zu missing, %zu failed\n", k,
                 shards, r.complete, r.runs, r.missing.size(), r.failed.size());
    for (const auto& m : r.missing) std::fprintf(stderr, "  missing: %s\n", m.c_str());
    for (const auto& f : r.failed) std::fprintf(stderr, "  failed: %s\n", f.c_str());
    const fs::path task_log = out / "slurm" / ("shard-" + std::to_string(k) + ".out");
    if (const std::string last = lastLine(task_log); !last.empty())
      std::fprintf(stderr, "  array task log %s: %s\n", task_log.string().c_str(), last.c_str());
  }
  return incomplete;
}

int mergeShards(const SweepPlan& plan, const std::string& sweep_file, const fs::path& out,
                int shards) {
  const std::optional<Json> record = readRecord(out);
  const MergeTally t = tallyShards(plan, out, shards);
  const int rows = writeSweepTables(plan, out.string(), core::localTimestamp());

  std::printf(
      "merge %s: %zu runs in %d shard%s: %d complete (%d reached the goal, %d failed honestly), %d "
      "missing, "
      "%d failed -> %s (%d rows), %s\n",
      plan.name.c_str(), plan.runs.size(), shards, shards == 1 ? "" : "s", t.complete, t.succeeded,
      t.failed_honestly, t.missing, t.errors, (out / "results.csv").string().c_str(), rows,
      (out / "results.ompl.log").string().c_str());
  std::fflush(stdout);  // the summary before the details on stderr, also when both go to one file
  const std::vector<int> incomplete = reportIncompleteShards(t, out, shards);
  std::vector<std::string> active;
  if (record) {
    const std::string job = record->value("job_id", "");
    active = activeTasks(job);
    if (!active.empty())
      std::fprintf(
          stderr,
          "job %s still has %zu array task%s queued or running (%s): merge again when %s ended\n",
          job.c_str(), active.size(), active.size() == 1 ? "" : "s", describeTasks(active).c_str(),
          active.size() == 1 ? "it has" : "they have");
  }
  // Resubmitting is refused while tasks of the job are still queued or running: no hint then.
  if (!incomplete.empty() && active.empty()) {
    const std::string abs_sweep = fs::absolute(sweep_file).string();
    std::fprintf(stderr,
                 "rerun the incomplete shards (only their missing runs run): softpath sweep %s "
                 "--slurm --shards %d "
                 "--out %s (submits shard%s %s), or one of them here: softpath sweep %s --shard "
                 "%d/%d --out %s\n",
                 shellQuote(abs_sweep).c_str(), shards, shellQuote(out.string()).c_str(),
                 incomplete.size() == 1 ? "" : "s", joinInts(incomplete, ",").c_str(),
                 shellQuote(abs_sweep).c_str(), incomplete.front(), shards,
                 shellQuote(out.string()).c_str());
  }
  return t.missing == 0 && t.errors == 0 ? 0 : 1;
}

}  // namespace

std::string arrayRange(const std::vector<int>& tasks) {
  std::string s;
  for (std::size_t i = 0; i < tasks.size();) {
    std::size_t j = i;
    while (j + 1 < tasks.size() && tasks[j + 1] == tasks[j] + 1) ++j;
    if (!s.empty()) s.push_back(',');
    s.append(std::to_string(tasks[i]));
    if (j > i) {
      s.push_back('-');
      s.append(std::to_string(tasks[j]));
    }
    i = j + 1;
  }
  return s;
}

std::vector<int> incompleteShards(const SweepPlan& plan, const std::string& out_dir, int shards) {
  std::vector<bool> incomplete(static_cast<std::size_t>(shards), false);
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    const int k = shardOf(i, shards);
    if (!incomplete[static_cast<std::size_t>(k - 1)] &&
        !sweepRunState(plan, plan.runs[i], out_dir).complete)
      incomplete[static_cast<std::size_t>(k - 1)] = true;
  }
  std::vector<int> out;
  for (int k = 1; k <= shards; ++k)
    if (incomplete[static_cast<std::size_t>(k - 1)]) out.push_back(k);
  return out;
}

std::string slurmArrayScript(const SweepPlan& plan, const std::string& sweep_file,
                             const std::string& out_dir, const std::string& executable, int jobs,
                             int shards, const std::vector<int>& tasks,
                             const SlurmOptions& options) {
  const fs::path out(out_dir);
  std::string array = arrayRange(tasks);
  if (options.array_parallel > 0) {
    array.push_back('%');
    array.append(std::to_string(options.array_parallel));
  }
  std::ostringstream s;
  s << "#!/bin/bash\n";
  s << "# softpath sweep " << plan.name << ": " << plan.runs.size() << " runs in " << shards
    << " shards, one array task per shard (docs/cluster.md).\n";
  s << "# Task K runs the runs i (0-based, in sweep order) with i % " << shards
    << " == K-1 into the shared output directory;\n";
  s << "# merge them with: softpath sweep " << shellQuote(sweep_file) << " --merge --out "
    << shellQuote(out_dir) << "\n";
  s << "#SBATCH --job-name=softpath-" << plan.name << "\n";
  s << "#SBATCH --array=" << array << "\n";
  s << "#SBATCH --ntasks=1\n";
  s << "#SBATCH --cpus-per-task=" << jobs << "\n";
  if (!options.partition.empty()) s << "#SBATCH --partition=" << options.partition << "\n";
  if (!options.time.empty()) s << "#SBATCH --time=" << options.time << "\n";
  s << "#SBATCH --output=" << shellQuote((out / "slurm" / "shard-%a.out").string()) << "\n";
  s << "#SBATCH --open-mode=append\n";
  s << "set -u\n";
  s << "echo \"shard ${SLURM_ARRAY_TASK_ID}/" << shards
    << " of job ${SLURM_ARRAY_JOB_ID} on $(hostname) at $(date -Is)\"\n";
  // The shard count is fixed here, not SLURM_ARRAY_TASK_COUNT: a resubmission of some tasks
  // (--array=2,4) must keep the same shards.
  s << "exec " << shellQuote(executable) << " sweep " << shellQuote(sweep_file)
    << " --shard \"${SLURM_ARRAY_TASK_ID}/" << shards << "\" --jobs " << jobs << " --out "
    << shellQuote(out_dir) << " --quiet\n";
  return s.str();
}

namespace {

// Checks the options of --slurm and --merge before anything is read: bad input of either kind
// writes and submits nothing. Returns sbatch's path when a job is to be submitted.
std::string checkSlurmRequest(const SlurmSweepRequest& req) {
  const SlurmOptions& o = req.slurm;
  // Options first, then the sweep file: bad input of either kind writes and submits nothing.
  if (!o.submit && !o.merge) {
    for (const auto& [given, name] :
         {std::pair{o.dry_run, "--dry-run"}, std::pair{!o.partition.empty(), "--partition"},
          std::pair{!o.time.empty(), "--time"},
          std::pair{o.array_parallel != -1, "--array-parallel"}})
      if (given) throw InputError(std::string(name) + ": only with --slurm");
    if (o.shards != -1)
      throw InputError("--shards: only with --slurm or --merge (--shard K/N runs one shard here)");
    throw InputError("sweep: neither --slurm nor --merge given");
  }
  if (o.submit && o.merge)
    throw InputError("--slurm and --merge: give one (--merge gathers what a --slurm array wrote)");
  const std::string mode = o.submit ? "--slurm" : "--merge";
  if (!req.shard.empty())
    throw InputError("--shard " + req.shard + " with " + mode + ": " +
                     (o.submit
                          ? "--slurm runs every shard as an array task (--shards N sets how many)"
                          : "--merge gathers every shard (--shards N says how many there were)"));
  if (o.shards != -1 && o.shards < 1)
    throw InputError("--shards " + std::to_string(o.shards) + ": must be at least 1");
  if (o.merge) {
    for (const auto& [given, name] :
         {std::pair{o.dry_run, "--dry-run"}, std::pair{!o.partition.empty(), "--partition"},
          std::pair{!o.time.empty(), "--time"},
          std::pair{o.array_parallel != -1, "--array-parallel"}})
      if (given) throw InputError(std::string(name) + ": only with --slurm");
  } else {
    if (req.jobs < 1)
      throw InputError("--jobs " + std::to_string(req.jobs) + ": must be at least 1");
    if (o.array_parallel != -1 && o.array_parallel < 1)
      throw InputError("--array-parallel " + std::to_string(o.array_parallel) +
                       ": must be at least 1 (the most array tasks running at once)");
    if (!o.time.empty() && !isSlurmTime(o.time))
      throw InputError(
          "--time '" + o.time +
          "': not a Slurm time limit (minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS)");
    if (!o.partition.empty() && !isPartitionList(o.partition))
      throw InputError("--partition '" + o.partition +
                       "': expected a partition name (letters, digits, _ - .), or a "
                       "comma-separated list of them");
  }
  std::string sbatch;
  if (o.submit && !o.dry_run) {
    sbatch = findOnPath("sbatch");
    if (sbatch.empty())
      throw InputError(
          "--slurm: sbatch not found on PATH (no Slurm client here?); --dry-run prints the job "
          "script "
          "without submitting it");
  }
  return sbatch;
}

// --merge: gathers the shards' runs of `out` into one table.
int mergeRequested(const SweepPlan& plan, const SlurmSweepRequest& req, const fs::path& out,
                   const std::optional<Json>& record) {
  const SlurmOptions& o = req.slurm;
  const int run_count = static_cast<int>(plan.runs.size());
  std::error_code ec;
  if (!fs::is_directory(out / "runs", ec))
    throw InputError(out.string() +
                     ": no runs to merge (nothing ran into this directory yet: submit the sweep "
                     "with --slurm, or run it, with --out " +
                     out.string() + ")");
  int shards = o.shards;
  if (shards < 0 && record && record->contains("shards") && (*record)["shards"].is_number_integer())
    shards = (*record)["shards"].get<int>();
  if (shards < 0) shards = 1;
  if (shards > run_count)
    throw InputError("--shards " + std::to_string(shards) + ": the sweep has " +
                     std::to_string(run_count) + " runs, so at most " + std::to_string(run_count) +
                     " shards");
  return mergeShards(plan, req.sweep_file, out, shards);
}

// The array's shard count: --shards, else the first submission's, else one per run (at most
// 1000).
int arrayShards(const SweepPlan& plan, const SlurmOptions& o, const std::optional<Json>& record) {
  const int run_count = static_cast<int>(plan.runs.size());
  int shards = o.shards;
  if (shards < 0) {
    // The same sweep submitted again keeps the shards of the first submission.
    if (record && record->contains("shards") && (*record)["shards"].is_number_integer() &&
        (*record)["shards"].get<int>() >= 1 && (*record)["shards"].get<int>() <= run_count)
      shards = (*record)["shards"].get<int>();
    else
      shards = defaultShards(plan);
  }
  if (shards > run_count)
    throw InputError("--shards " + std::to_string(shards) + ": the sweep has " +
                     std::to_string(run_count) + " runs, so at most " + std::to_string(run_count) +
                     " array tasks");
  return shards;
}

// A job of the same sweep still queued or running there would run the same runs twice.
void refuseWhileActive(const fs::path& out, const std::optional<Json>& record) {
  if (!record) return;
  const std::string job = record->value("job_id", "");
  const std::vector<std::string> active = activeTasks(job);
  if (!active.empty())
    throw InputError(out.string() + ": job " + job + " still has " + std::to_string(active.size()) +
                     " array task" + (active.size() == 1 ? "" : "s") +
                     " queued or running there (" + describeTasks(active) + "); wait for " +
                     (active.size() == 1 ? "it" : "them") + " (squeue -j " + job +
                     ") or cancel the job (scancel " + job +
                     "), then submit again: only the missing runs will run");
}

// Submits the script; the job id sbatch gives.
std::string submitScript(const std::string& sbatch, const fs::path& script_path) {
  const Captured sub = capture({sbatch, "--parsable", script_path.string()});
  // --parsable prints "<job id>" or "<job id>;<cluster>".
  const std::string first = trim(sub.output.substr(0, sub.output.find('\n')));
  const std::string job_id = first.substr(0, first.find(';'));
  const bool numeric = !job_id.empty() && std::all_of(job_id.begin(), job_id.end(), [](char c) {
    return std::isdigit(static_cast<unsigned char>(c));
  });
  if (sub.code != 0 || !numeric)
    throw InputError("sbatch " + script_path.string() + " failed (exit code " +
                     std::to_string(sub.code) + "): " + trim(sub.output));
  return job_id;
}

}  // namespace

int slurmSweep(const SlurmSweepRequest& req) {
  const SlurmOptions& o = req.slurm;
  const std::string sbatch = checkSlurmRequest(req);
  const SweepPlan plan = loadSweep(req.sweep_file);
  const fs::path out =
      fs::absolute(req.out_dir.empty() ? fs::path("out") / plan.name : fs::path(req.out_dir))
          .lexically_normal();
  const std::string sweep_abs = fs::absolute(req.sweep_file).lexically_normal().string();
  const int run_count = static_cast<int>(plan.runs.size());
  const std::optional<Json> record = readRecord(out);

  if (o.merge) return mergeRequested(plan, req, out, record);

  const int shards = arrayShards(plan, o, record);
  if (!o.dry_run) refuseWhileActive(out, record);

  // A rerun submits only the shards that still have runs to do; a finished sweep is merged.
  const std::vector<int> tasks = incompleteShards(plan, out.string(), shards);
  if (tasks.empty()) {
    std::fprintf(stderr, "sweep %s: all %d runs complete in %s: nothing to submit\n",
                 plan.name.c_str(), run_count, out.string().c_str());
    if (o.dry_run) return 0;
    return mergeShards(plan, req.sweep_file, out, shards);
  }
  const std::string exe = req.executable.empty() ? requireSelfExecutable() : req.executable;
  const std::string script =
      slurmArrayScript(plan, sweep_abs, out.string(), exe, req.jobs, shards, tasks, o);
  if (o.dry_run) {
    std::fputs(script.c_str(), stdout);
    return 0;
  }

  const fs::path slurm_dir = out / "slurm";
  std::error_code ec;
  fs::create_directories(out / "runs", ec);
  if (!ec) fs::create_directories(slurm_dir, ec);
  if (ec) throw InputError(out.string() + ": cannot create the output directory: " + ec.message());
  const fs::path script_path = slurm_dir / (plan.name + ".sbatch");
  writeFileAtomically(script_path, script);
  fs::permissions(script_path,
                  fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add, ec);

  const std::string job_id = submitScript(sbatch, script_path);
  Json rec;
  rec["job_id"] = job_id;
  rec["shards"] = shards;
  rec["tasks"] = tasks;
  rec["script"] = script_path.string();
  rec["sweep"] = sweep_abs;
  rec["executable"] = exe;
  rec["submitted_at"] = core::localTimestamp();
  writeFileAtomically(arrayRecord(out), rec.dump(2) + "\n");

  int runs_todo = 0;
  for (std::size_t i = 0; i < plan.runs.size(); ++i)
    if (std::find(tasks.begin(), tasks.end(), shardOf(i, shards)) != tasks.end() &&
        !sweepRunState(plan, plan.runs[i], out.string()).complete)
      ++runs_todo;
  std::printf(
      "sweep %s: submitted job %s: array tasks %s of %d shards, %d of %d runs to do -> %s\n",
      plan.name.c_str(), job_id.c_str(), arrayRange(tasks).c_str(), shards, runs_todo, run_count,
      out.string().c_str());
  std::printf("script %s; when the job has ended: softpath sweep %s --merge --out %s\n",
              script_path.string().c_str(), shellQuote(sweep_abs).c_str(),
              shellQuote(out.string()).c_str());
  return 0;
}

}  // namespace softpath::experiments
