#include "geometry/ExactVolume.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <stdexcept>
#include <string>

namespace softpath::geometry {

double exactVolume(const core::TriangleMesh& mesh) {
  // Accumulate in Epeck's underlying exact rational type rather than in its lazy FT: every double
  // is an exact rational, so the sum below has no rounding at all, and a lazy FT would build a DAG
  // as deep as the face count whose evaluation recurses (stack overflow on large meshes).
  using ET = CGAL::Epeck::Exact_kernel::FT;
  const int nv = mesh.numVertices();
  ET sixTimesVolume = 0;
  for (int f = 0; f < mesh.numFaces(); ++f) {
    ET p[3][3];
    for (int k = 0; k < 3; ++k) {
      const int vi = mesh.F(f, k);
      if (vi < 0 || vi >= nv)
        throw std::out_of_range("exactVolume: face " + std::to_string(f) + " references vertex " +
                                std::to_string(vi) + " of " + std::to_string(nv));
      for (int d = 0; d < 3; ++d) p[k][d] = ET(mesh.V(vi, d));
    }
    // det[a b c] = a . (b x c): six times the signed volume of the tetrahedron (origin, a, b, c).
    sixTimesVolume += p[0][0] * (p[1][1] * p[2][2] - p[1][2] * p[2][1]) -
                      p[0][1] * (p[1][0] * p[2][2] - p[1][2] * p[2][0]) +
                      p[0][2] * (p[1][0] * p[2][1] - p[1][1] * p[2][0]);
  }
  return CGAL::to_double(sixTimesVolume / ET(6));
}

}  // namespace softpath::geometry
