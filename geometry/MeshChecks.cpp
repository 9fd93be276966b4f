#include "geometry/MeshChecks.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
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

void checkBinaryStlFinite(const std::string& path, std::uintmax_t fileSize) {
  if (fileSize < 84) return;
  std::ifstream in(path, std::ios::binary);
  char header[80];
  std::uint32_t n = 0;
  if (!in.read(header, 80) || !in.read(reinterpret_cast<char*>(&n), 4)) return;
  if (84 + 50 * static_cast<std::uintmax_t>(n) != fileSize) return;  // not the binary layout
  for (std::uint32_t t = 0; t < n; ++t) {
    char rec[50];
    if (!in.read(rec, 50)) return;
    for (int k = 3; k < 12; ++k) {  // skip the normal, check the three corners
      float x;
      std::memcpy(&x, rec + 4 * k, sizeof x);
      if (!std::isfinite(x))
        throw core::InputError(path + ": triangle " + std::to_string(t + 1) +
                               " has a non-finite vertex coordinate");
    }
  }
}

std::string diagnoseObj(const std::string& path) {
  static const char* const kKnown[] = {
      "vt",     "vn",    "vp",       "bevel",  "lod",        "ctech",     "c_interp", "usemap",
      "usemtl", "stech", "d_interp", "mtllib", "shadow_obj", "trace_obj", "o",        "g",
      "s",      "p",     "cstype",   "deg",    "step",       "bmat",      "con",      "curv",
      "curv2",  "surf",  "parm",     "trim",   "hole",       "scrv",      "sp",       "end"};
  std::ifstream in(path, std::ios::binary);
  std::string line;
  for (long n = 1; std::getline(in, line); ++n) {
    std::istringstream ls(line);
    std::string kw;
    if (!(ls >> kw) || kw[0] == '#') continue;
    const std::string where = path + ":" + std::to_string(n) + ": ";
    if (kw == "v") {
      for (int k = 0; k < 3; ++k) {
        std::string tok;
        char* end = nullptr;
        if (!(ls >> tok)) return where + "vertex has fewer than 3 coordinates";
        const double x = std::strtod(tok.c_str(), &end);
        if (*end != '\0') return where + "malformed vertex coordinate";
        if (!std::isfinite(x)) return where + "non-finite vertex coordinate";
      }
    } else if (kw == "f") {
      std::string tok;
      while (ls >> tok) {
        char* end = nullptr;
        std::strtol(tok.c_str(), &end, 10);
        if (end == tok.c_str() || (*end != '\0' && *end != '/'))
          return where + "malformed face index";
      }
    } else if (std::find(std::begin(kKnown), std::end(kKnown), kw) == std::end(kKnown)) {
      const bool printable =
          kw.size() <= 16 &&
          std::all_of(kw.begin(), kw.end(), [](unsigned char ch) { return std::isprint(ch) != 0; });
      return where +
             (printable ? "unsupported OBJ statement '" + kw + "'" : std::string("not OBJ text"));
    }
  }
  return "";
}

void throwCountsBeyondFile(const std::string& path, const std::string& what,
                           std::uintmax_t fileSize) {
  throw core::InputError(path + ": header declares " + what + ", more than the " +
                         std::to_string(fileSize) + "-byte file can hold (truncated or corrupt)");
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
