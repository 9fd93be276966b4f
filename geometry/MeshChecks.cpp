#include "geometry/MeshChecks.h"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/Error.h"
#include "core/InputLimits.h"

namespace softpath::geometry {

void checkObjFaceIndices(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  long long vertices = 0, worst = 0;
  long worst_line = 0;
  std::string line, worst_token;
  for (long n = 1; std::getline(in, line); ++n) {
    std::size_t a = line.find_first_not_of(" \t");
    if (a == std::string::npos || a + 1 >= line.size()) continue;
    if (line[a] == 'v' && (line[a + 1] == ' ' || line[a + 1] == '\t')) {
      ++vertices;
      continue;
    }
    if (line[a] != 'f' || (line[a + 1] != ' ' && line[a + 1] != '\t')) continue;
    std::istringstream ls(line.substr(a + 2));
    for (std::string tok; ls >> tok;) {
      errno = 0;
      char* end = nullptr;
      const long long idx = std::strtoll(tok.c_str(), &end, 10);
      if (end == tok.c_str()) continue;  // diagnoseObj names malformed faces
      // Beyond an int no mesh is read anyway; an index that does not fit in 64 bits is refused
      // here.
      if (errno == ERANGE || std::llabs(idx) > INT_MAX)
        throw core::InputError(path + ":" + std::to_string(n) + ": face index " +
                               tok.substr(0, 40) + " is out of range (more than 2147483647)");
      if (std::llabs(idx) > worst) worst = std::llabs(idx), worst_line = n, worst_token = tok;
    }
  }
  if (worst > vertices)
    throw core::InputError(path + ":" + std::to_string(worst_line) + ": face index " +
                           worst_token.substr(0, 40) + " is out of range: the file has " +
                           std::to_string(vertices) + " vertices");
}

void checkCoordinate(const std::string& path, std::size_t vertex, double x, double y, double z) {
  const double m = std::max({std::abs(x), std::abs(y), std::abs(z)});
  if (m <= core::kMaxCoordinate) return;
  char b[64];
  std::snprintf(b, sizeof b, "%g", m);
  throw core::InputError(path + ": vertex " + std::to_string(vertex + 1) +
                         " has a coordinate of magnitude " + b +
                         ", beyond the limit of 1e12 (scale the mesh to a smaller unit)");
}

}  // namespace softpath::geometry
