#include "geometry/MeshIO.h"

// CGAL stays inside this translation unit: it is slow to compile and none of its types appear in
// the public interface.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/PLY/PLY_reader.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/Error.h"
#include "core/InputLimits.h"
#include "geometry/MeshChecks.h"

namespace softpath::geometry {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Polygon = std::vector<std::size_t>;
using Mesh = CGAL::Surface_mesh<Point>;
using core::InputError;

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return ext;
}

// 1-based line of a stream position, for messages.
long lineOf(const std::string& path, std::streamoff pos) {
  std::ifstream in(path, std::ios::binary);
  long line = 1;
  for (std::streamoff i = 0; i < pos && in; ++i)
    if (in.get() == '\n') ++line;
  return line;
}

// CGAL's ASCII OFF reader takes the colour, normal and texture entries of a vertex line (COFF,
// NOFF, STOFF, 4OFF) and the indices and colour of a face line from the numbers it found on the
// line without checking that they are there: a short, garbled or missing line reads past the end
// of its array. Colours, once one vertex (face) has them, are read for every later vertex (face)
// too. A face's size and indices are cast from double to size_t unchecked (undefined for a
// negative one; a huge size allocates that much). The lines are found and the numbers counted as
// CGAL does (File_scanner_OFF::scan_vertex, scan_facet): after the header's three counts, skip
// blanks and '#' lines; the rest of that line, up to a '#', is the element, its numbers read with
// CGAL's own parser. `in` stands right after the header's last count.
void checkOffBody(const std::string& path, std::ifstream& in, const std::string& magic,
                  long long nv, long long nf) {
  const std::string prefix = magic.substr(0, magic.size() - 3);
  const bool colors = prefix.find('C') != std::string::npos,
             normals = prefix.find('N') != std::string::npos,
             textures = prefix.find("ST") != std::string::npos;
  const std::size_t h = prefix.find('4') != std::string::npos ? 1 : 0;
  const std::size_t need = 3 + h + (normals ? 3 + h : 0) + (textures ? 2 + h : 0);
  std::string line;
  std::vector<double> entries;
  // Reads the next element line into `entries`; returns "file:line: <what> k of n".
  auto next = [&](const char* what, long long k, long long n) {
    for (in >> std::ws; in.peek() == '#'; in >> std::ws) std::getline(in, line);
    const std::streamoff at = in.tellg();
    if (!std::getline(in, line))
      throw InputError(
          path + ": " + what + " " + std::to_string(k + 1) + " of the " + std::to_string(n) +
          " the " + magic +
          " header declares is missing (truncated file, or a wrong count in the header)");
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream ls(line);
    entries.clear();
    for (double x; ls >> CGAL::IO::iformat(x);) entries.push_back(x);
    return path + ":" + std::to_string(at >= 0 ? lineOf(path, at) : 0) + ": " + what + " " +
           std::to_string(k + 1) + " of " + std::to_string(n);
  };
  // The colour entries after the `used` numbers of an element of a COFF file.
  auto checkColour = [&](const std::string& where, std::size_t extra, bool& coloured) {
    if (!colors) return;
    if (extra != 0 && extra != 1 && extra != 3 && extra != 4)
      throw InputError(where + " has " + std::to_string(extra) + " colour entries; a " + magic +
                       " colour is 1 (colour map index), 3 or 4 numbers");
    if (extra == 0 && coloured)
      throw InputError(
          where + " has no colour while earlier ones have one; give every one a colour, or none");
    coloured = coloured || extra != 0;
    // CGAL casts a colour-map index to int and indexes its map with it (clamped above only), and
    // r, g, b to unsigned char (times 255 unless all three are integers): out of range, the
    // cast is undefined (found by fuzzing).
    const double* c = entries.data() + (entries.size() - extra);
    if (extra == 1 && !(c[0] >= 0 && c[0] < 2147483648.0))
      throw InputError(where + ": colour map index " + std::to_string(c[0]) +
                       " is not a number >= 0");
    if (extra >= 3) {
      const bool integers =
          c[0] == std::floor(c[0]) && c[1] == std::floor(c[1]) && c[2] == std::floor(c[2]);
      for (int k = 0; k < 3; ++k) {
        const double byte = integers ? c[k] : 255.0 * c[k];
        if (!(byte > -1 && byte < 256))
          throw InputError(where + ": colour " + std::to_string(c[k]) +
                           (integers ? " is not in 0..255" : " is not in 0..1"));
      }
    }
  };
  bool coloured = false;
  for (long long v = 0; v < nv; ++v) {
    const std::string where = next("vertex", v, nv);
    if (entries.size() < need)
      throw InputError(where + " has " + std::to_string(entries.size()) + " numbers, a " + magic +
                       " vertex needs at least " + std::to_string(need) +
                       " (malformed or truncated)");
    checkColour(where, entries.size() - need, coloured);
  }
  coloured = false;
  for (long long f = 0; f < nf; ++f) {
    const std::string where = next("face", f, nf);
    const double size = entries.empty() ? -1 : entries[0];
    if (!(size >= 0) || size != std::floor(size) || size > static_cast<double>(entries.size()) - 1)
      throw InputError(where +
                       (entries.empty()
                            ? std::string(" is empty")
                            : " declares " + std::to_string(entries[0]) + " vertices but lists " +
                                  std::to_string(entries.size() - 1) + " numbers") +
                       "; a face is its vertex count, then that many vertex indices");
    const std::size_t n = static_cast<std::size_t>(size);
    for (std::size_t j = 1; j <= n; ++j)
      if (!(entries[j] >= 0) || entries[j] != std::floor(entries[j]) ||
          entries[j] >= static_cast<double>(nv))
        throw InputError(where + ": vertex index " + std::to_string(entries[j]) +
                         " is not one of 0.." + std::to_string(nv - 1));
    checkColour(where, entries.size() - 1 - n, coloured);
  }
}

struct PlyProperty {
  std::string type, size_type, name;  // size_type is set for a list
};
struct PlyElement {
  std::string name;
  long long count;
  std::vector<PlyProperty> properties;
};

bool isPlyFloatType(const std::string& t) {
  return t == "float" || t == "float32" || t == "double" || t == "float64";
}

// Calls f with a value of the C++ type CGAL's PLY reader uses for a declared type name; returns
// false for names CGAL does not know (it skips such properties without reading them).
template <class F>
bool withPlyType(const std::string& t, F&& f) {
  if (t == "char" || t == "int8") return f(std::int8_t{}), true;
  if (t == "uchar" || t == "uint8") return f(std::uint8_t{}), true;
  if (t == "short" || t == "int16") return f(std::int16_t{}), true;
  if (t == "ushort" || t == "uint16") return f(std::uint16_t{}), true;
  if (t == "int" || t == "int32") return f(std::int32_t{}), true;
  if (t == "uint" || t == "uint32") return f(std::uint32_t{}), true;
  if (t == "float" || t == "float32") return f(float{}), true;
  if (t == "double" || t == "float64") return f(double{}), true;
  return false;
}

// CGAL's PLY reader sizes each list from the count read in front of it before checking that the
// read worked: a huge or negative count, or one read past the end of the file (an uninitialised
// value), allocates without bound (found by fuzzing: 4.7 GB). Walk the body with CGAL's own value
// reader and bound every list by the bytes left in the file.
void checkPlyBody(const std::string& path, std::istream& in, int format,
                  const std::vector<PlyElement>& elements, std::uintmax_t fileSize) {
  const CGAL::IO::internal::PLY_read_typed_number<std::uint8_t> reader(
      "", static_cast<std::size_t>(format));
  for (const PlyElement& e : elements) {
    for (long long j = 0; j < e.count; ++j) {
      // Built only for a message: the walk runs over every element of the file.
      auto where = [&](const PlyProperty& p) {
        return path + ": PLY element '" + e.name + "' " + std::to_string(j + 1) + " of " +
               std::to_string(e.count) + ", property '" + p.name + "': ";
      };
      for (const PlyProperty& p : e.properties) {
        auto readValue = [&](auto v) {
          const auto value = reader.template read<decltype(v)>(in);
          if (in.fail()) {
            // CGAL's ASCII reader replaces the failed state by badbit alone, dropping eofbit.
            bool atEnd = in.eof();
            if (format == 0) {
              in.clear();
              in >> std::ws;
              atEnd = in.peek() == std::char_traits<char>::eof();
            }
            throw InputError(where(p) + (atEnd ? "file ends here (truncated)" : "malformed value"));
          }
          return static_cast<long double>(value);
        };
        if (p.size_type.empty()) {
          withPlyType(p.type, readValue);
          continue;
        }
        // CGAL reads a list only when it knows its item type and an integer size type.
        const bool known = !isPlyFloatType(p.size_type) && withPlyType(p.size_type, [](auto) {}) &&
                           withPlyType(p.type, [](auto) {});
        if (!known) continue;
        long double size = 0;
        withPlyType(p.size_type, [&](auto v) { size = readValue(v); });
        const std::streamoff at = in.tellg();
        const long double left = at < 0 ? 0 : static_cast<long double>(fileSize) - at;
        if (size < 0 || size > left)
          throw InputError(where(p) + "list of " + std::to_string(static_cast<long long>(size)) +
                           " entries, more than the " +
                           std::to_string(static_cast<long long>(left)) +
                           " bytes left in the file hold (truncated or corrupt)");
        for (long long i = 0; i < static_cast<long long>(size); ++i) withPlyType(p.type, readValue);
      }
    }
  }
}

// CGAL's OFF reader resizes its arrays to the counts in the header before reading anything, and
// the PLY reader loops over the declared counts: a corrupt header would allocate gigabytes.
// Every element needs at least a couple of bytes, so counts beyond the file size are refused.
void checkDeclaredCounts(const std::string& path, const std::string& ext, std::uintmax_t fileSize) {
  std::ifstream in(path, std::ios::binary);
  auto tooLarge = [&](const std::string& what) {
    throw InputError(path + ": header declares " + what + ", more than the " +
                     std::to_string(fileSize) + "-byte file can hold (truncated or corrupt)");
  };
  if (ext == ".off") {
    // Tokens of the ASCII header, skipping '#' comments; binary OFF is left to CGAL.
    auto next = [&](std::string& tok) {
      while (in >> tok) {
        if (tok[0] != '#') return true;
        std::string rest;
        std::getline(in, rest);
      }
      return false;
    };
    std::string tok;
    if (!next(tok) || tok.find("OFF") == std::string::npos) return;  // no keyword: plain vertices
    // CGAL reads the keyword's flags from its first characters and ignores what follows, so
    // "COFF<garbage>" would still turn on vertex colours: only the exact keywords pass.
    static const std::regex keyword("(ST)?C?N?4?n?OFF");
    if (!std::regex_match(tok, keyword)) {
      std::string shown;
      for (char ch : tok.substr(0, 16))
        shown += std::isprint(static_cast<unsigned char>(ch)) ? ch : '?';
      throw InputError(path + ":1: '" + shown +
                       "' is not an OFF keyword (OFF, COFF, NOFF, STOFF, 4OFF, nOFF, ...)");
    }
    const std::string magic = tok;
    // nOFF gives the dimension first; CGAL reads points of that many coordinates into 3D ones
    // (an out-of-range access for fewer than 3: found by fuzzing).
    if (tok.find("nOFF") != std::string::npos) {
      if (!next(tok)) return;
      if (tok != "3")
        throw InputError(path + ": " + magic + " dimension '" + tok.substr(0, 16) +
                         "': softpath reads three-dimensional meshes only");
    }
    std::string sv, sf, se;
    if (!next(sv) || sv == "BINARY" || !next(sf)) return;
    // CGAL reads the counts as numbers from wherever the stream stands, so a token such as "6-1"
    // gives it two counts and shifts every line after it past the checks below (a face size of
    // -1 then reaches its unchecked cast: found by fuzzing). The counts must be whole tokens.
    char* end = nullptr;
    // The whole token, an embedded NUL included, must be the number: CGAL stops reading there.
    auto whole = [&end](const std::string& tok) { return end == tok.c_str() + tok.size(); };
    const long long nv = std::strtoll(sv.c_str(), &end, 10);
    if (!whole(sv))
      throw InputError(path + ": malformed vertex count '" + sv + "' in the OFF header");
    const long long nf = std::strtoll(sf.c_str(), &end, 10);
    if (!whole(sf))
      throw InputError(path + ": malformed face count '" + sf + "' in the OFF header");
    if (nv < 0 || nf < 0) throw InputError(path + ": negative vertex or face count in OFF header");
    // Smallest ASCII vertex is "0 0 0\n", smallest face "0\n".
    if (static_cast<long double>(nv) * 6 + static_cast<long double>(nf) * 2 >
        static_cast<long double>(fileSize))
      tooLarge(std::to_string(nv) + " vertices and " + std::to_string(nf) + " faces");
    if (!next(se)) return;
    const long long ne = std::strtoll(se.c_str(), &end, 10);
    // CGAL would read the first vertex from what follows the number.
    if (!whole(se))
      throw InputError(path + ": malformed edge count '" + se + "' in the OFF header");
    // CGAL reads the edge count into an int and doubles it (signed overflow: found by fuzzing);
    // it is unused otherwise, but a file's edges are fewer than its bytes.
    if (ne < 0 || static_cast<std::uintmax_t>(ne) > fileSize)
      throw InputError(path + ": edge count " + se +
                       " in the OFF header is negative or more than the file can hold");
    checkOffBody(path, in, magic, nv, nf);
  } else if (ext == ".ply") {
    std::string line;
    // CGAL takes the first word of the first line, leading blanks skipped (a tab before "ply"
    // otherwise let a file past these checks: found by fuzzing).
    std::string magic;
    if (!std::getline(in, line) || !(std::istringstream(line) >> magic) || magic != "ply") return;
    long double minBytes = 0;
    long long count = 0, total = 0;
    int props = 0;
    std::vector<PlyElement> elements;
    int format = -1;  // CGAL's codes: 0 ASCII, 1 binary little endian, 2 binary big endian
    std::set<std::string> color_types;  // declared types of the current element's colour channels
    auto checkColors = [&](int n) {
      if (color_types.count("uchar") && color_types.size() > 1)
        throw InputError(
            path + ":" + std::to_string(n + 1) + ": PLY element '" + elements.back().name +
            "' mixes colour channel types; declare red, green and blue all uchar (or none)");
    };
    auto closeElement = [&] {
      minBytes += static_cast<long double>(count) * std::max(props, 1);
      total += count;
    };
    // CGAL reads header lines up to end_header or the end of the file, whichever comes first, and
    // then the declared elements from a failed stream, sizing a list from an uninitialised count.
    bool ended = false;
    int n = 0;
    for (; std::getline(in, line); ++n) {
      std::istringstream ls(line);
      std::string kw;
      ls >> kw;
      if (n == 0) {  // CGAL takes the format from the second word of the second line
        std::string fmt;
        ls >> fmt;
        format = fmt == "ascii"                  ? 0
                 : fmt == "binary_little_endian" ? 1
                 : fmt == "binary_big_endian"    ? 2
                                                 : -1;
        if (format < 0) return;  // CGAL refuses it
      } else if (kw == "element") {
        closeElement();
        std::string name;
        count = 0;
        props = 0;
        if (!(ls >> name >> count)) return;
        if (count < 0 || count > (1LL << 40))
          throw InputError(path + ": invalid element count in PLY header");
        elements.push_back({name, count, {}});
        checkColors(n);
        color_types.clear();
      } else if (kw == "property") {
        // CGAL's reader adds the property to the last element without checking there is one.
        if (elements.empty())
          throw InputError(path + ":" + std::to_string(n + 2) +
                           ": PLY header has a property before any element");
        ++props;
        PlyProperty p;
        ls >> p.type;
        if (p.type == "list") ls >> p.size_type >> p.type;
        ls >> p.name;
        elements.back().properties.push_back(p);
        // CGAL reads vertex coordinates as float or double without checking the declared type
        // (a null dereference otherwise), and a colour channel as uint8 once one of them is.
        const std::string& name = p.name;
        const std::string& type = p.type;
        if (elements.back().name == "vertex" || elements.back().name == "vertices") {
          if ((name == "x" || name == "y" || name == "z") &&
              (!p.size_type.empty() || !isPlyFloatType(type)))
            throw InputError(path + ":" + std::to_string(n + 2) + ": PLY vertex coordinate '" +
                             name + "' is declared " + (p.size_type.empty() ? type : "a list") +
                             "; it must be float or double");
        }
        static const std::set<std::string> channels = {"red", "green", "blue", "r", "g", "b"};
        if (channels.count(name)) color_types.insert(type == "uint8" ? "uchar" : type);
      } else if (kw == "end_header") {
        ended = true;
        break;
      }
    }
    if (!ended)
      throw InputError(path + ": PLY header has no end_header line (truncated or corrupt)");
    checkColors(n + 1);
    closeElement();
    // Each property takes at least one byte (binary uchar) or two (ASCII digit + space), and an
    // element without properties is still one vertex or face per count.
    if (minBytes > static_cast<long double>(fileSize))
      tooLarge(std::to_string(total) + " elements");
    checkPlyBody(path, in, format, elements, fileSize);
  }
}

// CGAL's binary STL reader de-duplicates corners through a std::map, where a NaN compares equal
// to everything and silently becomes some other vertex; check the raw floats first.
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
        throw InputError(path + ": triangle " + std::to_string(t + 1) +
                         " has a non-finite vertex coordinate");
    }
  }
}

// CGAL's readers only return false; for OBJ, the common hand-edited format, find the first line
// that CGAL would stumble on so the message can point at it. Returns "" if nothing is found.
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

// Drops consecutive repeated indices (including last == first), which readers produce for
// collapsed edges; what is left is what the polygon actually spans.
Polygon withoutRepeats(const Polygon& p) {
  Polygon out;
  out.reserve(p.size());
  for (std::size_t i : p)
    if (out.empty() || out.back() != i) out.push_back(i);
  while (out.size() > 1 && out.front() == out.back()) out.pop_back();
  return out;
}

// Triangulates a polygon with more than three corners by ear clipping in its best-fit plane.
// A plain fan breaks non-convex polygons and, from a corner with collinear neighbours, emits
// zero-area triangles whose removal would tear a hole; ear clipping avoids both for simple
// polygons and falls back to a fan for anything it cannot clip (degenerates are dropped later).
void triangulatePolygon(const std::vector<Point>& pts, const Polygon& poly,
                        std::vector<Polygon>& out) {
  const std::size_t n = poly.size();
  if (n == 3) {
    out.push_back(poly);
    return;
  }
  // Newell normal: robust plane normal for a non-planar or non-convex polygon.
  double nx = 0, ny = 0, nz = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Point& a = pts[poly[i]];
    const Point& b = pts[poly[(i + 1) % n]];
    nx += (a.y() - b.y()) * (a.z() + b.z());
    ny += (a.z() - b.z()) * (a.x() + b.x());
    nz += (a.x() - b.x()) * (a.y() + b.y());
  }
  // Project onto the coordinate plane most orthogonal to the normal, flipped so that the polygon
  // is counter-clockwise in 2D.
  const double ax = std::abs(nx), ay = std::abs(ny), az = std::abs(nz);
  int drop = 2;
  double sign = nz;
  if (ax >= ay && ax >= az) {
    drop = 0;
    sign = nx;
  } else if (ay >= az) {
    drop = 1;
    sign = ny;
  }
  std::vector<std::array<double, 2>> q(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Point& p = pts[poly[i]];
    const double c[3] = {p.x(), p.y(), p.z()};
    const int u = (drop + 1) % 3, v = (drop + 2) % 3;
    q[i] = {c[u], sign < 0 ? -c[v] : c[v]};
  }
  auto cross = [&](std::size_t a, std::size_t b, std::size_t c) {
    return (q[b][0] - q[a][0]) * (q[c][1] - q[a][1]) - (q[b][1] - q[a][1]) * (q[c][0] - q[a][0]);
  };
  std::vector<std::size_t> ring(n);
  for (std::size_t i = 0; i < n; ++i) ring[i] = i;
  while (ring.size() > 3) {
    bool clipped = false;
    const std::size_t m = ring.size();
    for (std::size_t k = 0; k < m && !clipped; ++k) {
      const std::size_t a = ring[(k + m - 1) % m], b = ring[k], c = ring[(k + 1) % m];
      if (!(cross(a, b, c) > 0)) continue;  // reflex or flat corner: not an ear
      bool empty = true;
      for (std::size_t t : ring) {
        if (t == a || t == b || t == c || poly[t] == poly[a] || poly[t] == poly[b] ||
            poly[t] == poly[c])
          continue;
        if (cross(a, b, t) >= 0 && cross(b, c, t) >= 0 && cross(c, a, t) >= 0) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      out.push_back({poly[a], poly[b], poly[c]});
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(k));
      clipped = true;
    }
    if (!clipped) break;
  }
  for (std::size_t k = 1; k + 1 < ring.size(); ++k)
    out.push_back({poly[ring[0]], poly[ring[k]], poly[ring[k + 1]]});
}

// Signed volume of the faces listed in `faces`, measured from their first vertex to limit
// cancellation far from the origin.
double signedVolume(const std::vector<Point>& pts, const std::vector<Polygon>& polys,
                    const std::vector<std::size_t>& faces) {
  if (faces.empty()) return 0.0;
  const Point& o = pts[polys[faces.front()][0]];
  double six = 0.0;
  for (std::size_t f : faces) {
    const auto a = pts[polys[f][0]] - o, b = pts[polys[f][1]] - o, c = pts[polys[f][2]] - o;
    six += a * CGAL::cross_product(b, c);
  }
  return six / 6.0;
}

// True when triangle t lists the same three corners as r in the same cyclic order.
bool sameCyclicOrder(const std::array<std::size_t, 3>& t, const std::array<std::size_t, 3>& r) {
  for (int s = 0; s < 3; ++s)
    if (t[0] == r[s] && t[1] == r[(s + 1) % 3] && t[2] == r[(s + 2) % 3]) return true;
  return false;
}

// CGAL holds a mesh in about ten times its file's size: 256 MiB of OBJ (about 3 million
// triangles) is already 2 GB of memory.
constexpr std::uintmax_t kMaxMeshBytes = 256 * core::kMiB;

core::TriangleMesh load(const std::string& path, MeshRole role, MeshLoadReport& rep) {
  const std::string ext = lowerExtension(path);
  if (ext != ".obj" && ext != ".off" && ext != ".stl" && ext != ".ply")
    throw InputError(path + ": unknown mesh file extension '" + ext +
                     "' (expected .obj, .off, .stl or .ply)");
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": mesh file not found");
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": not a regular file");
  core::checkInputFile(path, kMaxMeshBytes, "mesh file");
  if (!std::ifstream(path))
    throw InputError(path + ": cannot open mesh file: " + std::strerror(errno));
  const std::uintmax_t fileSize = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(path + ": cannot read mesh file size: " + ec.message());
  if (fileSize == 0) throw InputError(path + ": mesh file is empty");
  checkDeclaredCounts(path, ext, fileSize);
  if (ext == ".obj") checkObjFaceIndices(path);
  if (ext == ".stl") checkBinaryStlFinite(path, fileSize);

  std::vector<Point> points;
  std::vector<Polygon> polygons;
  bool ok = false;
  try {
    // The format follows the (case-insensitive) extension; CGAL returns false on a parse error.
    ok = CGAL::IO::read_polygon_soup(path, points, polygons, CGAL::parameters::verbose(false));
  } catch (const std::exception& e) {
    // Readers can throw on corrupt headers (e.g. bad_alloc for an absurd element count).
    throw InputError(path + ": cannot parse mesh file: " + e.what());
  }
  rep.input_vertices = static_cast<int>(points.size());
  rep.input_faces = static_cast<int>(polygons.size());
  if (!ok) {
    if (ext == ".obj") {
      const std::string why = diagnoseObj(path);
      if (!why.empty()) throw InputError(why);
    }
    throw InputError(path + ": cannot parse mesh file as " + ext.substr(1) +
                     " (corrupt, truncated, or not a mesh in this format)");
  }
  if (polygons.empty()) throw InputError(path + ": mesh file holds no faces");

  // Readers do not all check these (CGAL 5.5's OBJ reader lets index == #vertices through).
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Point& p = points[i];
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
      throw InputError(path + ": vertex " + std::to_string(i + 1) + " has a non-finite coordinate");
    checkCoordinate(path, i, p.x(), p.y(), p.z());
  }
  for (std::size_t f = 0; f < polygons.size(); ++f)
    for (std::size_t v : polygons[f])
      if (v >= points.size())
        throw InputError(path + ": face " + std::to_string(f + 1) + " references vertex " +
                         std::to_string(v + 1) + " but the file has " +
                         std::to_string(points.size()) + " vertices");

  rep.merged_vertices =
      static_cast<int>(PMP::merge_duplicate_points_in_polygon_soup(points, polygons));

  // Triangulate, dropping faces that span no area: repeated indices leave fewer than three
  // corners, and collinear corners (exact predicate) give zero area.
  std::vector<Polygon> triangles;
  triangles.reserve(polygons.size());
  for (const Polygon& raw : polygons) {
    const Polygon p = withoutRepeats(raw);
    if (p.size() < 3) {
      ++rep.removed_degenerate;
      continue;
    }
    std::vector<Polygon> tris;
    triangulatePolygon(points, p, tris);
    for (Polygon& t : tris) {
      if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0] ||
          CGAL::collinear(points[t[0]], points[t[1]], points[t[2]])) {
        ++rep.removed_degenerate;
        continue;
      }
      triangles.push_back(std::move(t));
    }
  }
  polygons.clear();
  // Keeps one face of each group with the same vertex set (whatever its orientation).
  rep.removed_duplicate =
      static_cast<int>(PMP::merge_duplicate_polygons_in_polygon_soup(points, triangles));
  PMP::remove_isolated_points_in_polygon_soup(points, triangles);
  if (triangles.empty()) throw InputError(path + ": mesh has no non-degenerate triangles");

  // orient_polygon_soup keeps polygon order and only reverses or re-indexes polygons in place,
  // so keep the input corners to tell afterwards which faces ended up flipped.
  const std::size_t uniquePoints = points.size();
  std::vector<std::array<std::size_t, 3>> before(triangles.size());
  for (std::size_t f = 0; f < triangles.size(); ++f)
    before[f] = {triangles[f][0], triangles[f][1], triangles[f][2]};
  std::map<Point, std::size_t> original;  // positions are unique after merging
  // Orients each component consistently; vertices where the surface is not a disk (edges with
  // more than two faces, parts touching at a vertex, orientation conflicts) are duplicated, which
  // turns touching parts into separate manifold components.
  const bool manifold = PMP::orient_polygon_soup(points, triangles);
  const std::size_t splitPoints = points.size() - uniquePoints;
  if (!manifold) {
    if (role == MeshRole::Robot)
      throw InputError(
          path + ": robot mesh is not manifold or not orientable (" + std::to_string(splitPoints) +
          " vertices had to be split: edges shared by more than two faces, parts touching at a "
          "vertex, or inconsistent orientation)");
    rep.warnings.push_back(
        path + ": " + std::to_string(splitPoints) +
        " non-manifold vertices split; touching parts are treated as separate components");
  }
  if (!PMP::is_polygon_soup_a_polygon_mesh(triangles))
    throw InputError(path + ": mesh could not be turned into a manifold surface");

  Mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, triangles, mesh);
  if (mesh.number_of_faces() != triangles.size() || mesh.number_of_vertices() != points.size())
    throw InputError(path + ": mesh could not be turned into a manifold surface");

  // Face i of the Surface_mesh is triangle i: polygon_soup_to_polygon_mesh adds them in order.
  auto [fcc, created] = mesh.add_property_map<Mesh::Face_index, std::size_t>("f:softpath_cc", 0);
  (void)created;
  const std::size_t ncc = PMP::connected_components(mesh, fcc);
  rep.components = static_cast<int>(ncc);

  std::vector<std::vector<std::size_t>> ccFaces(ncc);
  for (Mesh::Face_index f : mesh.faces()) ccFaces[fcc[f]].push_back(static_cast<std::size_t>(f));
  std::vector<int> borderEdges(ncc, 0);
  int totalBorder = 0;
  for (Mesh::Halfedge_index h : mesh.halfedges()) {
    if (!mesh.is_border(h)) continue;
    ++borderEdges[fcc[mesh.face(mesh.opposite(h))]];
    ++totalBorder;
  }

  if (role == MeshRole::Robot) {
    if (ncc != 1)
      throw InputError(path + ": robot mesh has " + std::to_string(ncc) +
                       " connected components; it must be one closed surface");
    if (totalBorder > 0)
      throw InputError(path + ": robot mesh is not closed (" + std::to_string(totalBorder) +
                       " border edges); it must be a watertight surface");
    rep.self_intersecting = PMP::does_self_intersect(mesh);
    if (rep.self_intersecting) throw InputError(path + ": robot mesh is self-intersecting");
  }

  // Closed components are oriented to enclose positive volume; flipping a whole component keeps
  // it consistent. Open ones keep the orientation orient_polygon_soup gave them.
  auto toOriginal = [&](std::size_t v) {
    if (v < uniquePoints) return v;
    if (original.empty())
      for (std::size_t i = 0; i < uniquePoints; ++i) original.emplace(points[i], i);
    return original.at(points[v]);
  };
  int openComponents = 0;
  std::vector<bool> flip(ncc, false);
  for (std::size_t c = 0; c < ncc; ++c) {
    if (borderEdges[c] > 0) {
      ++openComponents;
    } else {
      // "No volume" is relative to the component's own size, so small parts are not flagged.
      CGAL::Bbox_3 bb;
      for (std::size_t f : ccFaces[c])
        for (std::size_t v : triangles[f]) bb += points[v].bbox();
      const double diag =
          std::sqrt(CGAL::square(bb.xmax() - bb.xmin()) + CGAL::square(bb.ymax() - bb.ymin()) +
                    CGAL::square(bb.zmax() - bb.zmin()));
      const double vol = signedVolume(points, triangles, ccFaces[c]);
      if (std::abs(vol) <= 1e-12 * diag * diag * diag) {
        if (role == MeshRole::Robot) throw InputError(path + ": robot mesh encloses no volume");
        rep.warnings.push_back(path + ": a closed component encloses no volume");
      }
      flip[c] = vol < 0;
    }
    // Reoriented: most faces of the component now run opposite to how the file listed them.
    std::size_t reversed = 0;
    for (std::size_t f : ccFaces[c]) {
      const std::array<std::size_t, 3> now = {
          toOriginal(triangles[f][0]), toOriginal(triangles[f][1]), toOriginal(triangles[f][2])};
      if (sameCyclicOrder(now, before[f]) == flip[c]) ++reversed;
    }
    if (2 * reversed > ccFaces[c].size()) ++rep.reoriented_components;
    rep.flipped_faces += static_cast<int>(reversed);
  }
  if (rep.flipped_faces > 0)
    rep.warnings.push_back(path + ": " + std::to_string(rep.flipped_faces) + " of " +
                           std::to_string(triangles.size()) +
                           " faces were flipped so that every closed part faces outward");
  rep.closed = openComponents == 0;
  if (openComponents > 0)
    rep.warnings.push_back(path + ": " + std::to_string(openComponents) + " of " +
                           std::to_string(ncc) + " components are open (" +
                           std::to_string(totalBorder) +
                           " border edges): inside tests fall back to surface distance");

  core::TriangleMesh out;
  out.V.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i)
    out.V.row(static_cast<Eigen::Index>(i)) << points[i].x(), points[i].y(), points[i].z();
  out.F.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (Mesh::Face_index f : mesh.faces()) {
    const auto i = static_cast<std::size_t>(f);
    const Polygon& t = triangles[i];
    const bool rev = flip[fcc[f]];
    out.F.row(static_cast<Eigen::Index>(i)) << static_cast<int>(t[0]),
        static_cast<int>(rev ? t[2] : t[1]), static_cast<int>(rev ? t[1] : t[2]);
  }
  return out;
}

}  // namespace

core::TriangleMesh loadMesh(const std::string& path, MeshRole role, MeshLoadReport* report) {
  MeshLoadReport local;
  MeshLoadReport& rep = report ? *report : local;
  rep = MeshLoadReport{};
  rep.path = path;
  try {
    return load(path, role, rep);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    // A CGAL precondition or allocation failure on hostile input is still bad input.
    throw InputError(path + ": cannot process mesh: " + e.what());
  }
}

void writeObj(const std::string& path, const core::TriangleMesh& mesh) {
  const int nv = mesh.numVertices();
  for (int f = 0; f < mesh.numFaces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.F(f, k) < 0 || mesh.F(f, k) >= nv)
        throw InputError(path + ": cannot write OBJ: face " + std::to_string(f) +
                         " references vertex " + std::to_string(mesh.F(f, k)) + " of " +
                         std::to_string(nv));
  std::FILE* fp = std::fopen(path.c_str(), "w");
  if (!fp) throw InputError(path + ": cannot open for writing: " + std::strerror(errno));
  bool ok = true;
  // %.17g round-trips every double exactly.
  for (int i = 0; i < nv && ok; ++i)
    ok = std::fprintf(fp, "v %.17g %.17g %.17g\n", mesh.V(i, 0), mesh.V(i, 1), mesh.V(i, 2)) > 0;
  for (int f = 0; f < mesh.numFaces() && ok; ++f)
    ok = std::fprintf(fp, "f %d %d %d\n", mesh.F(f, 0) + 1, mesh.F(f, 1) + 1, mesh.F(f, 2) + 1) > 0;
  ok = std::ferror(fp) == 0 && ok;
  const int closeErr = std::fclose(fp);
  if (!ok || closeErr != 0)
    throw InputError(path + ": error while writing OBJ: " + std::strerror(errno));
}

}  // namespace softpath::geometry
