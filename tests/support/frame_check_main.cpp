// softpath_frame_check OUT_DIR...: the independent frame check of support/FrameCheck.h over every
// written frame of finished runs, one JSON line per run (the deepest node, obstacle vertex and
// edge chords, with their frames, and the counts deeper than the run's contact tolerance), for
// the measurements in docs/contact.md. Exit 2 when a directory has no result.json or frames.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/FrameCheck.h"

namespace fs = std::filesystem;
using namespace softpath::test_support;

namespace {

nlohmann::json checkRun(const fs::path& out) {
  const nlohmann::json r = readJson(out / "result.json");
  const double tolerance = r["resolved"]["contact_tolerance"];
  const std::vector<fs::path> frames = frameFiles(out);
  if (frames.empty()) throw std::runtime_error(out.string() + ": no frames");
  const Mesh first = readObj(frames.front());
  const SceneIndex scene(readObj(out / "scene.obj"), meanEdgeLength(first, uniqueEdges(first)));
  FrameContacts all;
  nlohmann::json worst = nlohmann::json::object();
  for (const fs::path& f : frames) {
    const FrameContacts c = checkFrame(scene, readObj(f), tolerance);
    const std::string name = f.filename().string();
    if (c.node_depth > all.node_depth) worst["node"] = name;
    if (c.obstacle_vertex_depth > all.obstacle_vertex_depth) worst["obstacle_vertex"] = name;
    if (c.robot_edge_depth > all.robot_edge_depth) worst["robot_edge"] = name;
    if (c.obstacle_edge_depth > all.obstacle_edge_depth) worst["obstacle_edge"] = name;
    all.merge(c);
  }
  return {{"run", out.string()},
          {"success", r["success"]},
          {"frames", frames.size()},
          {"tolerance", tolerance},
          {"node_depth", all.node_depth},
          {"obstacle_vertex_depth", all.obstacle_vertex_depth},
          {"robot_edge_depth", all.robot_edge_depth},
          {"obstacle_edge_depth", all.obstacle_edge_depth},
          {"nodes_over", all.nodes_over},
          {"obstacle_vertices_over", all.obstacle_vertices_over},
          {"robot_edges_over", all.robot_edges_over},
          {"obstacle_edges_over", all.obstacle_edges_over},
          {"simulator_max_penetration", r["physics"]["max_penetration"]},
          {"worst_frame", worst}};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: softpath_frame_check OUT_DIR...\n";
    return 2;
  }
  int code = 0;
  for (int i = 1; i < argc; ++i) {
    try {
      std::cout << checkRun(argv[i]).dump() << std::endl;
    } catch (const std::exception& e) {
      std::cerr << argv[i] << ": " << e.what() << "\n";
      code = 2;
    }
  }
  return code;
}
