#pragma once
// The cleanup every loaded mesh goes through, whichever reader read it: merge duplicate vertices,
// triangulate, drop degenerate and duplicated faces, orient each closed component outward, and
// for a robot require one closed manifold surface without self-intersections. CGAL does the work
// inside MeshCleanup.cpp only.
#include <string>

#include "core/TriangleMesh.h"
#include "geometry/MeshIO.h"
#include "geometry/MeshReaders.h"

namespace softpath::geometry {

// The soup as a mesh for `role`, counting what was changed in `report` (MeshLoadReport). Throws
// core::InputError naming `path` for a non-finite or too large coordinate, an index beyond the
// vertices, no triangle left, and what a robot mesh must not be (MeshRole).
core::TriangleMesh cleanUpMesh(const std::string& path, PolygonSoup soup, MeshRole role,
                               MeshLoadReport& report);

}  // namespace softpath::geometry
