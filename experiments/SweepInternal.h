#pragma once
// Internal to the sweep (SweepFile.cpp, SweepRunner.cpp, SweepTables.cpp): what a run directory
// holds, as the runner writes it and the tables read it back.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "experiments/Sweep.h"

namespace softpath::experiments::sweep_detail {

using Json = nlohmann::ordered_json;

// The last component of a dotted key, without an index: `obstacles[0].cup.wall` -> `wall`.
std::string lastComponent(const std::string& key);

std::optional<Json> readJson(const std::filesystem::path& p);

// A run is complete when its process ended and its result is readable: rerunning the sweep
// into the same DIR skips it. Runs interrupted or crashed have no `done` or no result and run
// again.
struct DoneMarker {
  int exit_code = -1;
  double wall_s = 0;
};
std::optional<DoneMarker> readDone(const std::filesystem::path& dir);

}  // namespace softpath::experiments::sweep_detail
