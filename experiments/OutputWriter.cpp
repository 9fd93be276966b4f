#include "experiments/OutputWriter.h"

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/Error.h"
#include "core/Files.h"

namespace softpath::experiments {

namespace fs = std::filesystem;

std::string objText(const core::TriangleMesh& mesh) {
  std::string s;
  s.reserve(40 * mesh.numVertices() + 20 * mesh.numFaces());
  char buf[96];
  for (int i = 0; i < mesh.numVertices(); ++i) {
    std::snprintf(buf, sizeof buf, "v %.9g %.9g %.9g\n", mesh.V(i, 0), mesh.V(i, 1), mesh.V(i, 2));
    s += buf;
  }
  for (int f = 0; f < mesh.numFaces(); ++f) {
    std::snprintf(buf, sizeof buf, "f %d %d %d\n", mesh.F(f, 0) + 1, mesh.F(f, 1) + 1, mesh.F(f, 2) + 1);
    s += buf;
  }
  return s;
}

OutputWriter::OutputWriter(std::string out_dir) : dir_(std::move(out_dir)) {
  std::error_code ec;
  fs::create_directories(fs::path(dir_) / "frames", ec);
  if (ec) throw core::InputError("--out " + dir_ + ": cannot create the output directory: " + ec.message());
  // Frames of an earlier run in the same directory would mix with this run's.
  for (const auto& entry : fs::directory_iterator(fs::path(dir_) / "frames")) fs::remove(entry.path());
  // So do an earlier run's result and log: the directory never pairs one run's result with
  // another's frames, even when this run is killed before it ends.
  fs::remove(fs::path(dir_) / "result.json", ec);
  fs::remove(fs::path(dir_) / "log.csv", ec);
  // The log grows under a temporary name and gets its own when the run ends (flush()).
  log_.open(fs::path(dir_) / "log.csv.tmp");
  if (!log_) throw core::InputError("--out " + dir_ + ": cannot write log.csv");
  log_ << "step,t,cx,cy,cz,volume,energy,max_strain,min_clearance,target_milestone,drive_scale,penetration\n";
}

void OutputWriter::writeMesh(const std::string& name, const core::TriangleMesh& mesh) const {
  core::writeFileAtomically((fs::path(dir_) / name).string(), objText(mesh));
}

void OutputWriter::writeFrame(int step, const core::TriangleMesh& surface) const {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06d.obj", step);
  core::writeFileAtomically((fs::path(dir_) / "frames" / name).string(), objText(surface));
}

void OutputWriter::logStep(const planning::StepRecord& r) {
  char buf[288];
  std::snprintf(buf, sizeof buf, "%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%.6g,%.6g\n", r.step, r.t, r.centroid.x(),
                r.centroid.y(), r.centroid.z(), r.volume, r.energy, r.max_strain, r.min_clearance, r.target_milestone,
                r.drive_scale, r.penetration);
  log_ << buf;
}

void OutputWriter::flush() {
  log_.close();
  if (!log_) throw std::runtime_error("cannot write " + dir_ + "/log.csv.tmp");
  fs::rename(fs::path(dir_) / "log.csv.tmp", fs::path(dir_) / "log.csv");
}

void OutputWriter::writeRoadmap(const planning::Roadmap& roadmap, int start, int goal,
                                const std::vector<std::vector<int>>& paths) const {
  nlohmann::json j;
  j["start"] = start;
  j["goal"] = goal;
  auto& ms = j["milestones"] = nlohmann::json::array();
  for (const auto& m : roadmap.milestones()) ms.push_back({m.position.x(), m.position.y(), m.position.z()});
  auto& ls = j["links"] = nlohmann::json::array();
  for (const auto& l : roadmap.links())
    ls.push_back({{"a", l.a}, {"b", l.b}, {"length", l.length}, {"weight", l.weight}, {"pruned", l.pruned},
                  {"checked", l.checked}, {"invalid", l.invalid}});
  j["paths"] = paths;  // every path estimate, in order: the first, then one per replan
  core::writeFileAtomically((fs::path(dir_) / "roadmap.json").string(), j.dump(1));
}

void OutputWriter::writeResult(const nlohmann::json& result) const {
  core::writeFileAtomically((fs::path(dir_) / "result.json").string(), result.dump(2) + "\n");
}

}  // namespace softpath::experiments
