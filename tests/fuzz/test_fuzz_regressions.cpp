// Every seed input (tests/fuzz/corpus/<target>/) and every input a fuzzer once crashed on
// (tests/fuzz/regressions/<target>/) through the fuzz targets' entry points: each must be
// accepted or rejected with core::InputError, never crash. Runs in every build, the sanitizer
// build included.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "FuzzTargets.h"

namespace fs = std::filesystem;

namespace {

const fs::path kFuzzDir = fs::path(SOFTPATH_SOURCE_DIR) / "tests" / "fuzz";

std::vector<std::uint8_t> readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// file name -> accepted, over the corpus and the regressions of one target.
std::map<std::string, bool> replay(const std::string& target) {
  std::map<std::string, bool> accepted;
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path dir = kFuzzDir / kind / target;
    if (!fs::is_directory(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (!entry.is_regular_file()) continue;
      const std::vector<std::uint8_t> bytes = readBytes(entry.path());
      SCOPED_TRACE(entry.path().string());
      const bool ok =
          target == "config" ? softpath::fuzz::loadConfigBytes(bytes.data(), bytes.size())
          : target == "viewer_json"
              ? softpath::fuzz::loadViewerJsonBytes(bytes.data(), bytes.size())
          : target == "viewer_obj" ? softpath::fuzz::loadViewerObjBytes(bytes.data(), bytes.size())
          : target == "sweep"
              ? softpath::fuzz::loadSweepBytes(bytes.data(), bytes.size())
              : softpath::fuzz::loadMeshBytes(bytes.data(), bytes.size(), "." + target);
      accepted[std::string(kind) + "/" + entry.path().filename().string()] = ok;
    }
  }
  return accepted;
}

}  // namespace

TEST(FuzzRegressions, ConfigInputsLoadOrFailCleanly) {
  const auto r = replay("config");
  ASSERT_GE(r.size(), 4u);
  EXPECT_TRUE(r.at("corpus/ball_in_cup.yaml"));
  EXPECT_TRUE(r.at("corpus/sealed_goal.yaml"));
  EXPECT_FALSE(r.at("corpus/malformed.yaml"));
}

TEST(FuzzRegressions, ObjInputsLoadOrFailCleanly) {
  const auto r = replay("obj");
  EXPECT_TRUE(r.at("corpus/tetra.obj"));
  EXPECT_TRUE(r.at("corpus/cube_quads.obj"));
  EXPECT_FALSE(r.at("corpus/open_negative_indices.obj"));  // open: no robot
}

TEST(FuzzRegressions, OffInputsLoadOrFailCleanly) {
  const auto r = replay("off");
  EXPECT_TRUE(r.at("corpus/tetra.off"));
  EXPECT_TRUE(r.at("corpus/cube.off"));
}

TEST(FuzzRegressions, StlInputsLoadOrFailCleanly) {
  const auto r = replay("stl");
  EXPECT_TRUE(r.at("corpus/tetra_ascii.stl"));
  EXPECT_TRUE(r.at("corpus/tetra_binary.stl"));
}

TEST(FuzzRegressions, PlyInputsLoadOrFailCleanly) {
  const auto r = replay("ply");
  EXPECT_TRUE(r.at("corpus/tetra_ascii.ply"));
  EXPECT_TRUE(r.at("corpus/tetra_binary.ply"));
}

// COLLADA and binary glTF through Assimp (geometry/AssimpMeshReader.cpp): the tetrahedra are a
// closed robot as well as an obstacle.
TEST(FuzzRegressions, ColladaAndGlbInputsLoadOrFailCleanly) {
  for (const char* target : {"dae", "glb"}) {
    SCOPED_TRACE(target);
    const auto r = replay(target);
    ASSERT_GE(r.size(), 2u);
    EXPECT_TRUE(r.at(std::string("corpus/tetra.") + target));
  }
}

// Every input under regressions/ once crashed or hung a reader; all of them are bad input, so
// each must now be refused with a clean error (a hang would stop this test: ctest's timeout).
TEST(FuzzRegressions, EveryFormerCrashIsRefusedAsBadInput) {
  const std::map<std::string, std::vector<std::string>> expected = {
      {"config",
       {"comma_as_document.yaml", "comma_after_flow_sequence.yaml", "comma_after_tag.yaml"}},
      {"off",
       {"coff_vertex_line_without_colour.off", "coff_keyword_with_trailing_garbage.off",
        "garbled_vertex_count.off", "coff_vertex_on_the_counts_line_and_missing.off",
        "coff_colour_then_none.off", "coff_truncated_vertices.off", "negative_face_index.off",
        "nul_after_the_edge_count.off", "edge_count_overflows_int.off",
        "noff_of_dimension_two.off"}},
      {"ply",
       {"property_before_element.ply", "integer_vertex_coordinates.ply",
        "mixed_colour_channel_types.ply", "list_size_read_past_the_end.ply",
        "no_end_header_huge_vertex_count.ply", "tab_before_the_magic_word.ply"}},
      {"dae", {"float_array_without_its_count.dae"}},
      {"obj", {}},
      {"stl", {}}};
  for (const auto& [target, names] : expected) {
    const auto r = replay(target);
    for (const std::string& name : names)
      EXPECT_EQ(r.count("regressions/" + name), 1u) << target << ": " << name;
    for (const auto& [name, ok] : r) {
      if (name.rfind("regressions/", 0) == 0) {
        EXPECT_FALSE(ok) << target << ": " << name << " was accepted";
      }
    }
  }
}

TEST(FuzzRegressions, ViewerJsonInputsLoadOrFailCleanly) {
  const auto r = replay("viewer_json");
  EXPECT_TRUE(r.at("corpus/result.json"));
  EXPECT_TRUE(r.at("corpus/roadmap.json"));
  EXPECT_TRUE(r.at("corpus/nested.json"));
}

TEST(FuzzRegressions, ViewerObjInputsLoadOrFailCleanly) {
  const auto r = replay("viewer_obj");
  EXPECT_TRUE(r.at("corpus/rest.obj"));
  EXPECT_TRUE(r.at("corpus/quad.obj"));
  EXPECT_TRUE(r.at("corpus/normals.obj"));
}

TEST(FuzzRegressions, SweepInputsLoadOrFailCleanly) {
  const auto r = replay("sweep");
  EXPECT_TRUE(r.at("corpus/small.yaml"));
  EXPECT_TRUE(r.at("corpus/groups.yaml"));
  EXPECT_TRUE(r.at("corpus/alias.yaml"));
}
