#pragma once
// Loading and writing triangle meshes (OBJ, OFF, STL, PLY; the readers are in MeshReaders.h) with
// the cleanup applied to every loaded mesh (MeshCleanup.h): merge duplicate vertices, drop
// degenerate and duplicated faces, orient each closed component outward. No library type appears
// here.
#include <string>
#include <vector>

#include "core/TriangleMesh.h"

namespace softpath::geometry {

enum class MeshRole {
  Robot,    // must be one closed, manifold, outward-oriented surface without self-intersections
  Obstacle  // may hold several closed parts that touch or overlap; an open mesh is a warning
};

struct MeshLoadReport {
  std::string path;
  int input_vertices = 0, input_faces = 0;
  int merged_vertices = 0;         // duplicates merged
  int removed_degenerate = 0;      // zero-area or repeated-index faces dropped
  int removed_duplicate = 0;       // faces repeated with the same vertex set dropped
  int reoriented_components = 0;   // components whose orientation was flipped to face outward
  int flipped_faces = 0;           // faces reversed to make their component consistent and outward
  int components = 0;              // connected components after cleanup
  bool closed = false;             // every component is closed (each edge shared by an even number
                                   // of faces with balanced orientation)
  bool self_intersecting = false;  // only computed for MeshRole::Robot
  std::vector<std::string> warnings;
};

// Throws core::InputError naming the file (and line where the reader reports one) for a missing
// or unreadable file, an unknown extension, no triangles, non-finite coordinates, and (Robot) an
// open, non-manifold or self-intersecting surface.
core::TriangleMesh loadMesh(const std::string& path, MeshRole role,
                            MeshLoadReport* report = nullptr);

// Wavefront OBJ, vertices in order ("v x y z"), faces 1-based ("f a b c"). Throws on IO failure.
void writeObj(const std::string& path, const core::TriangleMesh& mesh);

}  // namespace softpath::geometry
