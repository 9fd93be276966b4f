#pragma once
// Writes an experiment's output directory (docs/design.md#output): result.json, log.csv, rest.obj,
// frames/frame_NNNNNN.obj, scene.obj and roadmap.json. Files that describe a finished state are
// written to a temporary name and renamed (core/Files.h), so a reader never sees half a file.
#include <Eigen/Core>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/TriangleMesh.h"
#include "planning/PathQuery.h"
#include "planning/Roadmap.h"

namespace softpath::experiments {

std::string objText(const core::TriangleMesh& mesh);

class OutputWriter {
 public:
  // Creates out_dir and out_dir/frames (throws core::InputError if it cannot).
  explicit OutputWriter(std::string out_dir);

  const std::string& dir() const { return dir_; }
  void writeMesh(const std::string& name, const core::TriangleMesh& mesh) const;  // rest.obj, scene.obj
  void writeFrame(int step, const core::TriangleMesh& surface) const;
  void logStep(const planning::StepRecord& r);  // appends one row to log.csv (log.csv.tmp until flush())
  void writeRoadmap(const planning::Roadmap& roadmap, int start, int goal, const std::vector<std::vector<int>>& paths) const;
  void writeResult(const nlohmann::json& result) const;
  // Ends the log: log.csv.tmp becomes log.csv. Call once, after the last logStep().
  void flush();

 private:
  std::string dir_;
  std::ofstream log_;
};

}  // namespace softpath::experiments
