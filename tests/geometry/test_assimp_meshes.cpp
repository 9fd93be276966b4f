// Meshes in Assimp's formats (COLLADA, glTF, GLB): read through geometry/AssimpMeshReader.cpp into
// the same cleanup and checks as the CGAL readers, with node transforms applied and the same
// messages on bad input (the file named, core::InputError).
#include <gtest/gtest.h>

#include <unistd.h>
#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "core/Error.h"
#include "geometry/ExactVolume.h"
#include "geometry/MeshIO.h"

namespace softpath::geometry {
namespace {

namespace fs = std::filesystem;
using core::TriangleMesh;

const fs::path kSource = SOFTPATH_SOURCE_DIR;
const fs::path kData = kSource / "tests" / "geometry" / "data";

// 8 KiB of random bytes.
std::string garbage() {
  std::mt19937 rng(2718);
  std::string bytes(8192, '\0');
  for (char& c : bytes) c = static_cast<char>(rng() & 0xff);
  return bytes;
}

Eigen::AlignedBox3d bounds(const TriangleMesh& m) {
  Eigen::AlignedBox3d b;
  for (int i = 0; i < m.numVertices(); ++i) b.extend(Eigen::Vector3d(m.vertex(i)));
  return b;
}

class AssimpMeshes : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("softpath_assimp_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string p = (dir_ / name).string();
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  std::string slurp(const fs::path& p) const {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  fs::path dir_;
};

// The COLLADA Parasol S Tunnel (scripts/mesh_to_collada_gltf.py from the OBJ beside it) is the
// OBJ's mesh: the same triangles after cleanup, the same box, the same enclosed volume.
TEST_F(AssimpMeshes, ColladaEnvironmentIsTheObjItWasMadeFrom) {
  MeshLoadReport dae_report, obj_report;
  const TriangleMesh dae = loadMesh((kSource / "experiments/envs/STunnel_env.dae").string(),
                                    MeshRole::Obstacle, &dae_report);
  const TriangleMesh obj = loadMesh((kSource / "experiments/envs/STunnel_env.obj").string(),
                                    MeshRole::Obstacle, &obj_report);
  EXPECT_EQ(dae.numFaces(), obj.numFaces());
  EXPECT_EQ(dae.numVertices(), obj.numVertices());
  EXPECT_TRUE(bounds(dae).isApprox(bounds(obj), 1e-6));
  EXPECT_NEAR(exactVolume(dae), exactVolume(obj), 1e-6 * std::abs(exactVolume(obj)));
  EXPECT_EQ(dae_report.closed, obj_report.closed);
  EXPECT_EQ(dae_report.components, obj_report.components);
}

// glTF and GLB robots: the ellipsoid of the S Tunnel benchmark, placed by a node translation of
// (1, 2, 3); loaded as a robot it is one closed outward surface, moved by exactly that.
TEST_F(AssimpMeshes, GltfAndGlbRobotsAreClosedAndMovedByTheirNode) {
  const TriangleMesh obj = loadMesh(
      (kSource / "experiments/benchmark/robots/stunnel_ellipsoid.obj").string(), MeshRole::Robot);
  for (const char* name : {"stunnel_ellipsoid_moved.gltf", "stunnel_ellipsoid_moved.glb"}) {
    SCOPED_TRACE(name);
    MeshLoadReport report;
    const TriangleMesh m = loadMesh((kData / name).string(), MeshRole::Robot, &report);
    EXPECT_TRUE(report.closed);
    EXPECT_EQ(report.components, 1);
    EXPECT_EQ(m.numFaces(), obj.numFaces());
    EXPECT_NEAR(exactVolume(m), exactVolume(obj), 1e-6 * exactVolume(obj));
    EXPECT_GT(exactVolume(m), 0);
    const Eigen::Vector3d shift = bounds(m).center() - bounds(obj).center();
    EXPECT_TRUE(shift.isApprox(Eigen::Vector3d(1, 2, 3), 1e-5)) << shift.transpose();
  }
}

// Broken files of Assimp's formats are bad input naming the file, as a broken OBJ is.
TEST_F(AssimpMeshes, BrokenFilesAreBadInputNamingTheFile) {
  const std::string dae = slurp(kSource / "experiments/envs/STunnel_env.dae");
  const std::string glb = slurp(kData / "stunnel_ellipsoid_moved.glb");
  const std::string cases[][2] = {
      {"truncated.dae", dae.substr(0, dae.size() / 2)},
      {"not_xml.dae", "this is not COLLADA\n"},
      {"truncated.glb", glb.substr(0, glb.size() / 3)},
      {"bad_json.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [ {"},
      {"no_faces.gltf",
       "{\"asset\": {\"version\": \"2.0\"}, \"scenes\": [{\"nodes\": []}], \"scene\": 0}"},
      {"empty.fbx", ""},
      {"garbage.dae", garbage()},
      {"garbage.glb", "glTF" + garbage()},
      {"garbage.3ds", garbage()},
      {"garbage.fbx", garbage()},
  };
  for (const auto& [name, text] : cases) {
    SCOPED_TRACE(name);
    const std::string path = write(name, text);
    try {
      loadMesh(path, MeshRole::Obstacle);
      ADD_FAILURE() << "accepted " << name;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

// An extension neither CGAL nor Assimp reads is refused with the formats that are.
TEST_F(AssimpMeshes, UnknownExtensionNamesTheFormatsRead) {
  const std::string path = write("scene.xyz9", "v 0 0 0\n");
  try {
    loadMesh(path, MeshRole::Obstacle);
    ADD_FAILURE();
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(".dae"), std::string::npos) << what;
    EXPECT_NE(what.find(".obj"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace softpath::geometry
