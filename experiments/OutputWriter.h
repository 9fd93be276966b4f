#pragma once
// Writes an experiment's output directory (docs/design.md#output): result.json, log.csv, rest.obj,
// frames/frame_NNNNNN.obj, scene.obj and roadmap.json. The run owns DIR while it writes
// (OutputLock.h): every file goes into DIR/.softpath-staging first (core/Files.h), and commit()
// moves them into DIR at the end, the previous run's files out first and result.json last, so
// that DIR always holds one run's files. The user's own files in DIR and DIR/frames are left alone.
#include <Eigen/Core>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/TriangleMesh.h"
#include "experiments/OutputLock.h"
#include "planning/PathQuery.h"
#include "planning/Roadmap.h"

namespace softpath::experiments {

// OBJ text: `v` and `f` lines; a mesh without faces (an open rod's nodes) is one `l` polyline.
std::string objText(const core::TriangleMesh& mesh);

class OutputWriter {
 public:
  // Takes DIR's lock and creates the staging directory (throws core::InputError if it cannot).
  explicit OutputWriter(std::string out_dir);
  ~OutputWriter();

  const std::string& dir() const { return dir_; }
  void writeMesh(const std::string& name, const core::TriangleMesh& mesh);  // rest.obj, scene.obj
  void writeFrame(int step, const core::TriangleMesh& surface);
  void logStep(
      const planning::StepRecord& r);  // appends one row to log.csv (staged until commit())
  void writeRoadmap(const planning::Roadmap& roadmap, int start, int goal,
                    const std::vector<std::vector<int>>& paths);
  void writeResult(const nlohmann::json& result);
  void writeJson(const std::string& name, const nlohmann::json& j);  // moving_obstacles.json
  // Ends the log. Call once, after the last logStep().
  void flush();
  // Moves the staged files into DIR. Call once, after writeResult().
  void commit();

 private:
  std::string staged(const std::string& name) const;
  void write(const std::string& name, const std::string& contents);
  std::string dir_, staging_;
  std::unique_ptr<RunLock> lock_;
  std::ofstream log_;
  std::vector<std::string> files_;  // staged, relative to staging_, in the order written
  bool committed_ = false, failed_ = false;
};

}  // namespace softpath::experiments
