#pragma once
// Enclosed volume of a closed triangle surface computed with exact arithmetic (CGAL's exact
// constructions kernel), as the reference for the fast prism formula of core/Volume.h.
#include "core/TriangleMesh.h"

namespace softpath::geometry {

double exactVolume(const core::TriangleMesh& mesh);

}  // namespace softpath::geometry
