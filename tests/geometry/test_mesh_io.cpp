// Mesh loading and writing: the cleanup pipeline (merge, degenerate/duplicate removal,
// orientation), role checks (robot vs obstacle) and error reporting on bad files.
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "core/Error.h"
#include "geometry/ExactVolume.h"
#include "geometry/MeshIO.h"
#include "geometry/MeshReaders.h"
#include "geometry/Primitives.h"

namespace softpath::geometry {
namespace {

namespace fs = std::filesystem;
using core::TriangleMesh;

class MeshIO : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("softpath_meshio_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string p = file(name);
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

  fs::path dir_;
};

// OBJ text with one "v" line per vertex and one "f" line per face (1-based); `soup` gives every
// face its own three vertices, `flip` reverses every face.
std::string objText(const TriangleMesh& m, bool soup = false, bool flip = false) {
  std::ostringstream os;
  os.precision(17);
  if (soup) {
    for (int f = 0; f < m.numFaces(); ++f)
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d p = m.vertex(m.F(f, k));
        os << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
      }
    for (int f = 0; f < m.numFaces(); ++f) {
      const int b = 3 * f + 1;
      if (flip)
        os << "f " << b << ' ' << b + 2 << ' ' << b + 1 << '\n';
      else
        os << "f " << b << ' ' << b + 1 << ' ' << b + 2 << '\n';
    }
    return os.str();
  }
  for (int i = 0; i < m.numVertices(); ++i)
    os << "v " << m.V(i, 0) << ' ' << m.V(i, 1) << ' ' << m.V(i, 2) << '\n';
  for (int f = 0; f < m.numFaces(); ++f) {
    const int a = m.F(f, 0) + 1, b = m.F(f, 1) + 1, c = m.F(f, 2) + 1;
    if (flip)
      os << "f " << a << ' ' << c << ' ' << b << '\n';
    else
      os << "f " << a << ' ' << b << ' ' << c << '\n';
  }
  return os.str();
}

TriangleMesh unitBox() { return box(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()); }

// Expects loadMesh to throw InputError whose message names the file and contains `mention`.
void expectInputError(const std::string& path, MeshRole role, const std::string& mention = "") {
  try {
    loadMesh(path, role);
    ADD_FAILURE() << "expected InputError for " << path;
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    if (!mention.empty()) {
      EXPECT_NE(what.find(mention), std::string::npos) << what;
    }
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got other exception: " << e.what();
  }
}

TEST_F(MeshIO, WriteLoadRoundTripPreservesVerticesAndFaces) {
  TriangleMesh m = icosphere(1.3, 2, Eigen::Vector3d(0.1, 0.2, 0.3));
  m.V(0, 0) += 1e-13;  // a value that needs all 17 digits
  const std::string p = file("sphere.obj");
  writeObj(p, m);
  MeshLoadReport rep;
  const TriangleMesh back = loadMesh(p, MeshRole::Robot, &rep);
  ASSERT_EQ(back.numVertices(), m.numVertices());
  ASSERT_EQ(back.numFaces(), m.numFaces());
  EXPECT_TRUE(back.V == m.V);  // bit-exact
  EXPECT_TRUE(back.F == m.F);
  EXPECT_EQ(rep.path, p);
  EXPECT_EQ(rep.input_vertices, 162);
  EXPECT_EQ(rep.input_faces, 320);
  EXPECT_EQ(rep.merged_vertices, 0);
  EXPECT_EQ(rep.removed_degenerate, 0);
  EXPECT_EQ(rep.removed_duplicate, 0);
  EXPECT_EQ(rep.reoriented_components, 0);
  EXPECT_EQ(rep.components, 1);
  EXPECT_TRUE(rep.closed);
  EXPECT_FALSE(rep.self_intersecting);
  EXPECT_TRUE(rep.warnings.empty());
}

TEST_F(MeshIO, DuplicatedVerticesAreMerged) {
  const std::string p = write("soup.obj", objText(unitBox(), /*soup=*/true));
  MeshLoadReport rep;
  const TriangleMesh m = loadMesh(p, MeshRole::Robot, &rep);
  EXPECT_EQ(rep.input_vertices, 36);
  EXPECT_EQ(rep.merged_vertices, 28);
  EXPECT_EQ(m.numVertices(), 8);
  EXPECT_EQ(m.numFaces(), 12);
  EXPECT_TRUE(rep.closed);
  EXPECT_DOUBLE_EQ(exactVolume(m), 1.0);
}

TEST_F(MeshIO, InsideOutBoxIsReoriented) {
  const std::string p = write("flipped.obj", objText(unitBox(), false, /*flip=*/true));
  MeshLoadReport rep;
  const TriangleMesh m = loadMesh(p, MeshRole::Robot, &rep);
  EXPECT_EQ(rep.reoriented_components, 1);
  EXPECT_EQ(rep.flipped_faces, 12);
  ASSERT_EQ(rep.warnings.size(), 1u);  // repaired, and the user is told
  EXPECT_NE(rep.warnings[0].find("12 of 12 faces were flipped"), std::string::npos)
      << rep.warnings[0];
  EXPECT_DOUBLE_EQ(exactVolume(m), 1.0);
}

TEST_F(MeshIO, SingleFlippedFaceIsFixedWithoutCountingTheComponent) {
  TriangleMesh b = unitBox();
  std::swap(b.F(5, 1), b.F(5, 2));
  const std::string p = write("oneflip.obj", objText(b));
  MeshLoadReport rep;
  const TriangleMesh m = loadMesh(p, MeshRole::Robot, &rep);
  EXPECT_EQ(rep.reoriented_components, 0);  // the component as a whole kept its orientation
  EXPECT_EQ(rep.flipped_faces, 1);
  ASSERT_EQ(rep.warnings.size(), 1u);
  EXPECT_NE(rep.warnings[0].find("1 of 12 faces were flipped"), std::string::npos)
      << rep.warnings[0];
  EXPECT_DOUBLE_EQ(exactVolume(m), 1.0);
}

TEST_F(MeshIO, DegenerateFacesAreRemoved) {
  // A closed box plus a repeated-index face and a zero-area face through an extra point on an
  // edge (which then becomes isolated and must disappear too).
  std::string text = objText(unitBox());
  text += "v 0.5 0 0\n";  // vertex 9, on the edge between vertices 1 (0,0,0) and 2 (1,0,0)
  text += "f 1 1 2\n";
  text += "f 1 9 2\n";
  text += "f 3 4\n";  // two corners only
  const std::string p = write("degenerate.obj", text);
  MeshLoadReport rep;
  const TriangleMesh m = loadMesh(p, MeshRole::Robot, &rep);
  EXPECT_EQ(rep.input_faces, 15);
  EXPECT_EQ(rep.removed_degenerate, 3);
  EXPECT_EQ(m.numFaces(), 12);
  EXPECT_EQ(m.numVertices(), 8);
  EXPECT_TRUE(rep.closed);
  EXPECT_DOUBLE_EQ(exactVolume(m), 1.0);
}

TEST_F(MeshIO, DuplicateFacesAreRemoved) {
  std::string text = objText(unitBox());
  text += "f 1 3 4\n";  // same as face 1 (0, 2, 3) of the box
  text += "f 1 4 3\n";  // same vertex set, other orientation
  const std::string p = write("dup.obj", text);
  MeshLoadReport rep;
  const TriangleMesh m = loadMesh(p, MeshRole::Robot, &rep);
  EXPECT_EQ(rep.removed_duplicate, 2);
  EXPECT_EQ(m.numFaces(), 12);
  EXPECT_DOUBLE_EQ(exactVolume(m), 1.0);
}

TEST_F(MeshIO, PolygonsAreTriangulatedIncludingNonConvex) {
  // An L-shaped prism: non-convex hexagonal caps, quad sides. A fan from a reflex corner would
  // cover area outside the L and get the volume wrong.
  const double L[6][2] = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  std::ostringstream os;
  for (int z = 0; z < 2; ++z)
    for (const auto& q : L) os << "v " << q[0] << ' ' << q[1] << ' ' << z << '\n';
  // Start the caps at the reflex corner (index 4, 1-based) to defeat a naive fan.
  os << "f 4 3 2 1 6 5\n";     // bottom, normal -z
  os << "f 10 11 12 7 8 9\n";  // top, normal +z
  for (int i = 0; i < 6; ++i) {
    const int a = i + 1, b = (i + 1) % 6 + 1;
    os << "f " << a << ' ' << b << ' ' << b + 6 << ' ' << a + 6 << '\n';
  }
  const std::string p = write("lprism.obj", os.str());
  MeshLoadReport rep;
  const TriangleMesh m = loadMesh(p, MeshRole::Robot, &rep);
  EXPECT_EQ(rep.input_faces, 8);
  EXPECT_EQ(m.numFaces(), 2 * 4 + 6 * 2);
  EXPECT_EQ(rep.removed_degenerate, 0);
  EXPECT_DOUBLE_EQ(exactVolume(m), 3.0);
}

TEST_F(MeshIO, OpenBoxIsRefusedAsRobotButLoadsAsObstacle) {
  TriangleMesh b = unitBox();
  TriangleMesh open;
  open.V = b.V;
  open.F = b.F.topRows(10);  // drop the two triangles of the last side
  const std::string p = file("open.obj");
  writeObj(p, open);
  expectInputError(p, MeshRole::Robot, "closed");
  MeshLoadReport rep;
  const TriangleMesh m = loadMesh(p, MeshRole::Obstacle, &rep);
  EXPECT_EQ(m.numFaces(), 10);
  EXPECT_FALSE(rep.closed);
  EXPECT_EQ(rep.components, 1);
  ASSERT_EQ(rep.warnings.size(), 1u);
  EXPECT_NE(rep.warnings[0].find("open"), std::string::npos) << rep.warnings[0];
}

TEST_F(MeshIO, OverlappingBoxesAreTwoObstacleComponentsButNoRobot) {
  TriangleMesh two = unitBox();
  TriangleMesh second = box(Eigen::Vector3d::Constant(0.5), Eigen::Vector3d::Constant(1.5));
  // Make `second` inside-out except for face 0, so that orient_polygon_soup and the outward
  // step must agree on flipping the other eleven faces, and only that component.
  for (int f = 1; f < second.numFaces(); ++f) std::swap(second.F(f, 1), second.F(f, 2));
  two.append(second);
  const std::string p = file("two.obj");
  writeObj(p, two);
  MeshLoadReport rep;
  const TriangleMesh m = loadMesh(p, MeshRole::Obstacle, &rep);
  EXPECT_EQ(rep.components, 2);
  EXPECT_TRUE(rep.closed);
  EXPECT_EQ(rep.reoriented_components, 1);
  EXPECT_EQ(m.numFaces(), 24);
  EXPECT_DOUBLE_EQ(exactVolume(m), 2.0);  // both parts outward (overlap counted twice)
  expectInputError(p, MeshRole::Robot, "components");
}

TEST_F(MeshIO, BoxesSharingAVertexAreSplitForObstaclesAndRefusedForRobots) {
  // Two boxes meeting at the single point (1, 1, 1), written with that vertex shared.
  TriangleMesh a = unitBox();
  TriangleMesh b = box(Eigen::Vector3d::Ones(), Eigen::Vector3d::Constant(2.0));
  std::ostringstream os;
  os.precision(17);
  for (int i = 0; i < a.numVertices(); ++i)
    os << "v " << a.V(i, 0) << ' ' << a.V(i, 1) << ' ' << a.V(i, 2) << '\n';
  for (int i = 0; i < b.numVertices(); ++i)
    os << "v " << b.V(i, 0) << ' ' << b.V(i, 1) << ' ' << b.V(i, 2) << '\n';
  for (int f = 0; f < a.numFaces(); ++f)
    os << "f " << a.F(f, 0) + 1 << ' ' << a.F(f, 1) + 1 << ' ' << a.F(f, 2) + 1 << '\n';
  for (int f = 0; f < b.numFaces(); ++f)
    os << "f " << b.F(f, 0) + 9 << ' ' << b.F(f, 1) + 9 << ' ' << b.F(f, 2) + 9 << '\n';
  const std::string p = write("touch.obj", os.str());
  MeshLoadReport rep;
  const TriangleMesh m = loadMesh(p, MeshRole::Obstacle, &rep);
  EXPECT_EQ(rep.merged_vertices, 1);
  EXPECT_EQ(rep.components, 2);
  EXPECT_TRUE(rep.closed);
  EXPECT_EQ(m.numVertices(), 16);  // the pinch vertex is duplicated again
  EXPECT_DOUBLE_EQ(exactVolume(m), 2.0);
  EXPECT_FALSE(rep.warnings.empty());
  expectInputError(p, MeshRole::Robot, "manifold");
}

TEST_F(MeshIO, SelfIntersectingRobotIsRefused) {
  // One closed component whose corner (1, 1, 1) is pushed down through the bottom side.
  TriangleMesh b = unitBox();
  b.V.row(7) << 0.5, 0.5, -0.5;
  const std::string p = file("selfx.obj");
  writeObj(p, b);
  expectInputError(p, MeshRole::Robot, "self-intersecting");
  MeshLoadReport rep;
  EXPECT_NO_THROW(loadMesh(p, MeshRole::Obstacle, &rep));
  EXPECT_EQ(rep.components, 1);
}

TEST_F(MeshIO, FlatClosedSurfaceIsWarnedForObstaclesAndRefusedForRobots) {
  // A tetrahedron squashed into the plane z = 0: closed, but it bounds nothing.
  const std::string p = write("flat_tet.obj",
                              "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0.25 0.25 0\n"
                              "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  MeshLoadReport rep;
  EXPECT_NO_THROW(loadMesh(p, MeshRole::Obstacle, &rep));
  EXPECT_TRUE(rep.closed);
  ASSERT_EQ(rep.warnings.size(), 1u);
  EXPECT_NE(rep.warnings[0].find("no volume"), std::string::npos) << rep.warnings[0];
  expectInputError(p, MeshRole::Robot);
}

TEST_F(MeshIO, OtherFormatsLoad) {
  const std::string off = write("tet.off",
                                "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                                "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  const std::string stl = write("tet.stl",
                                "solid tet\n"
                                "facet normal 0 0 -1\n outer loop\n  vertex 0 0 0\n  vertex 0 1 "
                                "0\n  vertex 1 0 0\n endloop\nendfacet\n"
                                "facet normal 0 -1 0\n outer loop\n  vertex 0 0 0\n  vertex 1 0 "
                                "0\n  vertex 0 0 1\n endloop\nendfacet\n"
                                "facet normal -1 0 0\n outer loop\n  vertex 0 0 0\n  vertex 0 0 "
                                "1\n  vertex 0 1 0\n endloop\nendfacet\n"
                                "facet normal 1 1 1\n outer loop\n  vertex 1 0 0\n  vertex 0 1 0\n "
                                " vertex 0 0 1\n endloop\nendfacet\n"
                                "endsolid tet\n");
  const std::string ply =
      write("tet.ply",
            "ply\nformat ascii 1.0\nelement vertex 4\n"
            "property double x\nproperty double y\nproperty double z\n"
            "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
            "0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
            "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  const std::string upper = write("TET.OFF",
                                  "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                                  "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  for (const std::string& p : {off, stl, ply, upper}) {
    MeshLoadReport rep;
    TriangleMesh m;
    ASSERT_NO_THROW(m = loadMesh(p, MeshRole::Robot, &rep)) << p;
    EXPECT_EQ(m.numVertices(), 4) << p;
    EXPECT_EQ(m.numFaces(), 4) << p;
    EXPECT_TRUE(rep.closed) << p;
    EXPECT_DOUBLE_EQ(exactVolume(m), 1.0 / 6.0) << p;
  }
}

// A file of an unknown extension is told every extension a reader takes, so a reader added to the
// table (MeshReaders.cpp) is offered to the user without another edit.
TEST_F(MeshIO, UnknownExtensionListsEveryReadersExtension) {
  const std::string path = write("points.xyz", "0 0 0\n");
  try {
    loadMesh(path, MeshRole::Obstacle);
    ADD_FAILURE() << "expected InputError for " << path;
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    ASSERT_FALSE(meshReaders().empty());
    for (const MeshReader& reader : meshReaders())
      for (const std::string& ext : reader.extensions)
        EXPECT_NE(what.find(ext), std::string::npos) << ext << " missing from: " << what;
  }
}

TEST_F(MeshIO, BadFilesThrowInputErrorNamingThePath) {
  expectInputError(file("missing.obj"), MeshRole::Obstacle, "not found");
  expectInputError(write("points.xyz", "0 0 0\n1 0 0\n"), MeshRole::Obstacle, "extension");
  expectInputError(write("noext", "v 0 0 0\n"), MeshRole::Obstacle, "extension");
  expectInputError(write("empty.obj", ""), MeshRole::Obstacle, "empty");
  expectInputError(write("empty.stl", ""), MeshRole::Obstacle);
  expectInputError(write("empty.off", ""), MeshRole::Obstacle);
  expectInputError(write("empty.ply", ""), MeshRole::Obstacle);
  expectInputError(write("nan.obj", "# comment\nv 1 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"),
                   MeshRole::Obstacle, "nan.obj:3: non-finite");
  expectInputError(write("inf.obj", "v inf 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), MeshRole::Obstacle,
                   "non-finite");
  expectInputError(write("huge.obj", "v 1e999 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
                   MeshRole::Obstacle, "non-finite");
  expectInputError(write("nan.off", "OFF\n3 1 0\nnan 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                   MeshRole::Obstacle);
  expectInputError(write("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"), MeshRole::Obstacle);
  expectInputError(write("range0.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"), MeshRole::Obstacle);
  expectInputError(write("nofaces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"), MeshRole::Obstacle);
  expectInputError(write("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n"), MeshRole::Obstacle,
                   "degenerate");
  expectInputError(write("text.obj", "this is not a mesh\n"), MeshRole::Obstacle,
                   "text.obj:1: unsupported OBJ statement 'this'");
  expectInputError(write("short.obj", "v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n"), MeshRole::Obstacle,
                   "short.obj:2:");
  fs::create_directories(file("dir.obj"));
  expectInputError(file("dir.obj"), MeshRole::Obstacle);

  // Binary garbage under every supported extension: an error, never a crash or an empty mesh.
  std::mt19937 rng(12345);
  std::string garbage(8192, '\0');
  for (char& ch : garbage) ch = static_cast<char>(rng() & 0xff);
  for (const char* ext : {".obj", ".off", ".stl", ".ply"})
    expectInputError(write(std::string("garbage") + ext, garbage), MeshRole::Obstacle);
  // Garbage after a plausible header.
  expectInputError(write("garbage_header.ply",
                         "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n"
                         "property float x\nproperty float y\nproperty float z\nend_header\n" +
                             garbage),
                   MeshRole::Obstacle);
  expectInputError(write("garbage_header.off", "OFF\n100000000 1 0\n" + garbage),
                   MeshRole::Obstacle);
}

// CGAL's OFF and PLY readers read past their arrays on these (found by fuzzing,
// tests/fuzz/regressions/): each is refused before CGAL sees it, naming the line where there is
// one; the well-formed variants still load.
TEST_F(MeshIO, OffAndPlyHeadersCgalMisreadsAreRefused) {
  const std::string faces = "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const std::string coff = write("tet_coff.off",
                                 "COFF\n4 4 0\n# colours: rgb, rgba, index, rgb\n0 0 0 255 0 0\n"
                                 "1 0 0 0 1 0 0.5\n\n0 1 0 7\n0 0 1 0 0 255\n" +
                                     faces);
  const std::string noff = write(
      "tet_noff.off", "NOFF\n4 4 0\n0 0 0 0 0 -1\n1 0 0 1 0 0\n0 1 0 0 1 0\n0 0 1 0 0 1\n" + faces);
  for (const std::string& p : {coff, noff}) {
    TriangleMesh m;
    ASSERT_NO_THROW(m = loadMesh(p, MeshRole::Robot)) << p;
    EXPECT_EQ(m.numFaces(), 4) << p;
  }
  expectInputError(write("keyword.off", "COFF-\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                   MeshRole::Obstacle, "keyword.off:1: 'COFF-' is not an OFF keyword");
  expectInputError(write("short.off", "COFF\n3 1 0\n0 0 0 1 1 1\n1 0\n0 1 0 1 1 1\n3 0 1 2\n"),
                   MeshRole::Obstacle, "short.off:4: vertex 2 of 3 has 2 numbers");
  expectInputError(write("two.off", "COFF\n3 1 0\n0 0 0 1 1\n1 0 0 1 1\n0 1 0 1 1\n3 0 1 2\n"),
                   MeshRole::Obstacle, "two.off:3: vertex 1 of 3 has 2 colour entries");
  expectInputError(
      write("then_none.off", "COFF\n3 1 0\n0 0 0 1 1 1\n1 0 0\n0 1 0 1 1 1\n3 0 1 2\n"),
      MeshRole::Obstacle,
      "then_none.off:4: vertex 2 of 3 has no colour while earlier ones have one");
  expectInputError(write("negative.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"),
                   MeshRole::Obstacle, "negative.off:6: face 1 of 1: vertex index -1");
  expectInputError(write("huge_face.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n1e18 0 1 2\n"),
                   MeshRole::Obstacle, "huge_face.off:6: face 1 of 1 declares");
  expectInputError(
      write("face_colour.off", "COFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 1 1 1\n3 0 2 1\n"),
      MeshRole::Obstacle, "face_colour.off:7: face 2 of 2 has no colour");
  // CGAL reads the first vertex from what follows the counts on their line.
  expectInputError(write("counts_line.off", "COFF\n3 1 0 1 0 1 255 0 0\n0 1 0\n0 0 1\n3 0 1 2\n"),
                   MeshRole::Obstacle, "counts_line.off:3: vertex 2 of 3 has no colour");
  expectInputError(write("truncated.off", "COFF\n3 1 0\n0 0 0 1 1 1\n1 0 0 1 1 1\n"),
                   MeshRole::Obstacle, "vertex 3 of the 3 the COFF header declares is missing");
  expectInputError(write("count.off", "COFF\n3x 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                   MeshRole::Obstacle, "malformed vertex count '3x'");
  expectInputError(write("dim2.off", "nOFF\n2\n3 1 0\n0 0\n1 0\n0 1\n3 0 1 2\n"),
                   MeshRole::Obstacle,
                   "dim2.off: nOFF dimension '2': softpath reads three-dimensional meshes only");
  {
    TriangleMesh m;
    ASSERT_NO_THROW(
        m = loadMesh(write("tet_noff3.off", "nOFF\n3\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n" + faces),
                     MeshRole::Robot));
    EXPECT_EQ(m.numFaces(), 4);
  }
  expectInputError(write("edges.off", "OFF\n3 1 1420856963\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                   MeshRole::Obstacle,
                   "edges.off: edge count 1420856963 in the OFF header is negative or more than "
                   "the file can hold");
  const std::string ply_head = "ply\nformat ascii 1.0\nelement vertex 4\n";
  const std::string ply_tail =
      "element face 4\nproperty list uchar int vertex_indices\nend_header\n";
  expectInputError(write("int.ply", ply_head + "property int x\nproperty int y\nproperty int z\n" +
                                        ply_tail + "0 0 0\n1 0 0\n0 1 0\n0 0 1\n" + faces),
                   MeshRole::Obstacle, "int.ply:4: PLY vertex coordinate 'x' is declared int");
  expectInputError(
      write("mixed.ply", ply_head +
                             "property float x\nproperty float y\nproperty float z\n"
                             "property uchar red\nproperty float green\nproperty uchar blue\n" +
                             ply_tail),
      MeshRole::Obstacle, "mixes colour channel types");
  expectInputError(write("orphan.ply", "ply\nformat ascii 1.0\nproperty float x\n" + ply_tail),
                   MeshRole::Obstacle,
                   "orphan.ply:3: PLY header has a property before any element");
  const std::string rgb = write(
      "rgb.ply", ply_head +
                     "property float x\nproperty float y\nproperty float z\n"
                     "property uchar red\nproperty uchar green\nproperty uchar blue\n" +
                     ply_tail + "0 0 0 1 2 3\n1 0 0 1 2 3\n0 1 0 1 2 3\n0 0 1 1 2 3\n" + faces);
  EXPECT_NO_THROW(loadMesh(rgb, MeshRole::Robot));
}

// CGAL's PLY reader sizes a list from the count in front of it before checking the read: a huge
// count, or one read past the end of the file or of a header without end_header, allocated
// gigabytes (found by fuzzing). Every list is bounded by the bytes left; valid binary files load.
TEST_F(MeshIO, PlyListSizesAreBoundedByTheFile) {
  const std::string head =
      "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 4\nproperty list uint int vertex_indices\nend_header\n";
  const std::string verts = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  expectInputError(
      write("huge_list.ply", "ply\nformat ascii 1.0\n" + head + verts + "3000000000 0 2 1\n"),
      MeshRole::Obstacle,
      "huge_list.ply: PLY element 'face' 1 of 4, property 'vertex_indices': list of "
      "3000000000 entries, more than the");
  expectInputError(
      write("short_ascii.ply", "ply\nformat ascii 1.0\n" + head + verts + "3 0 2 1\n3 0 1\n"),
      MeshRole::Obstacle, "PLY element 'face' 2 of 4, property 'vertex_indices': file ends here");
  expectInputError(
      write("no_end.ply", "ply\nformat ascii 1.0\nelement face 1\nproperty list int int v\n"),
      MeshRole::Obstacle, "no_end.ply: PLY header has no end_header line");

  // The same tetrahedron in both binary byte orders.
  auto binary = [&](bool big, std::uint32_t firstSize, bool truncate) {
    std::string data = std::string("ply\nformat ") +
                       (big ? "binary_big_endian" : "binary_little_endian") + " 1.0\n" + head;
    auto put = [&](auto v) {
      char b[sizeof v];
      std::memcpy(b, &v, sizeof v);
      if (big) std::reverse(b, b + sizeof v);
      data.append(b, sizeof v);
    };
    const float xyz[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (const auto& v : xyz)
      for (float c : v) put(c);
    const std::int32_t faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    for (int f = 0; f < 4; ++f) {
      put(f == 0 ? firstSize : std::uint32_t{3});
      for (std::int32_t i : faces[f]) put(i);
    }
    if (truncate) data.resize(data.size() - 2);
    return data;
  };
  for (bool big : {false, true}) {
    const std::string tag = big ? "be" : "le";
    TriangleMesh m;
    ASSERT_NO_THROW(
        m = loadMesh(write("tet_" + tag + ".ply", binary(big, 3, false)), MeshRole::Robot))
        << tag;
    EXPECT_EQ(m.numFaces(), 4) << tag;
    EXPECT_DOUBLE_EQ(exactVolume(m), 1.0 / 6.0) << tag;
    expectInputError(write("huge_" + tag + ".ply", binary(big, 0xffffffffu, false)),
                     MeshRole::Obstacle, "list of 4294967295 entries");
    expectInputError(
        write("cut_" + tag + ".ply", binary(big, 3, true)), MeshRole::Obstacle,
        "PLY element 'face' 4 of 4, property 'vertex_indices': file ends here (truncated)");
  }
}

TEST_F(MeshIO, NonFiniteBinaryStlIsRefused) {
  // Binary STL stores raw floats, so a NaN reaches the soup and must be caught after reading.
  std::string data(80, ' ');
  const std::uint32_t n = 1;
  data.append(reinterpret_cast<const char*>(&n), 4);
  const float tri[12] = {0, 0, 1, 0, 0, 0, std::nanf(""), 0, 0, 0, 1, 0};  // normal, then 3 corners
  data.append(reinterpret_cast<const char*>(tri), sizeof tri);
  data.append(2, '\0');
  expectInputError(write("nan.stl", data), MeshRole::Obstacle, "non-finite");
}

TEST_F(MeshIO, WriteObjFailsNamingThePath) {
  const std::string p = file("no/such/dir/out.obj");
  try {
    writeObj(p, unitBox());
    ADD_FAILURE() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace softpath::geometry
