// Checks of an OFF file made before CGAL's OFF reader sees it (MeshChecks.h: checkOffFile).
#include <CGAL/IO/io.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "core/Error.h"
#include "geometry/MeshChecks.h"

namespace softpath::geometry {
namespace {

using core::InputError;

// 1-based line of a stream position, for messages.
long lineOf(const std::string& path, std::streamoff pos) {
  std::ifstream in(path, std::ios::binary);
  long line = 1;
  for (std::streamoff i = 0; i < pos && in; ++i)
    if (in.get() == '\n') ++line;
  return line;
}

// What the checks of the body need from the header.
struct OffHeader {
  std::string magic;  // the keyword: OFF, COFF, NOFF, STOFF, 4OFF, nOFF, ...
  long long vertices = 0, faces = 0;
};

// Tokens of the ASCII header, skipping '#' comments; binary OFF is left to CGAL.
bool nextHeaderToken(std::ifstream& in, std::string& tok) {
  while (in >> tok) {
    if (tok[0] != '#') return true;
    std::string rest;
    std::getline(in, rest);
  }
  return false;
}

// The keyword and, for nOFF, its dimension. False when the file has no keyword (plain vertices)
// or ends first: CGAL judges such a file itself.
bool readOffKeyword(const std::string& path, std::ifstream& in, std::string& magic) {
  std::string tok;
  if (!nextHeaderToken(in, tok) || tok.find("OFF") == std::string::npos) return false;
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
  magic = tok;
  // nOFF gives the dimension first; CGAL reads points of that many coordinates into 3D ones
  // (an out-of-range access for fewer than 3: found by fuzzing).
  if (tok.find("nOFF") != std::string::npos) {
    if (!nextHeaderToken(in, tok)) return false;
    if (tok != "3")
      throw InputError(path + ": " + magic + " dimension '" + tok.substr(0, 16) +
                       "': softpath reads three-dimensional meshes only");
  }
  return true;
}

// CGAL's OFF reader resizes its arrays to the counts in the header before reading anything: a
// corrupt header would allocate gigabytes. Counts beyond what the file can hold are refused. False
// when CGAL judges the file itself (binary OFF, or a header that ends early).
bool readOffCounts(const std::string& path, std::ifstream& in, std::uintmax_t fileSize,
                   OffHeader& header) {
  std::string sv, sf, se;
  if (!nextHeaderToken(in, sv) || sv == "BINARY" || !nextHeaderToken(in, sf)) return false;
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
  if (!whole(sf)) throw InputError(path + ": malformed face count '" + sf + "' in the OFF header");
  if (nv < 0 || nf < 0) throw InputError(path + ": negative vertex or face count in OFF header");
  // Smallest ASCII vertex is "0 0 0\n", smallest face "0\n".
  if (static_cast<long double>(nv) * 6 + static_cast<long double>(nf) * 2 >
      static_cast<long double>(fileSize))
    throwCountsBeyondFile(
        path, std::to_string(nv) + " vertices and " + std::to_string(nf) + " faces", fileSize);
  if (!nextHeaderToken(in, se)) return false;
  const long long ne = std::strtoll(se.c_str(), &end, 10);
  // CGAL would read the first vertex from what follows the number.
  if (!whole(se)) throw InputError(path + ": malformed edge count '" + se + "' in the OFF header");
  // CGAL reads the edge count into an int and doubles it (signed overflow: found by fuzzing);
  // it is unused otherwise, but a file's edges are fewer than its bytes.
  if (ne < 0 || static_cast<std::uintmax_t>(ne) > fileSize)
    throw InputError(path + ": edge count " + se +
                     " in the OFF header is negative or more than the file can hold");
  header.vertices = nv;
  header.faces = nf;
  return true;
}

// CGAL's ASCII OFF reader takes the colour, normal and texture entries of a vertex line (COFF,
// NOFF, STOFF, 4OFF) and the indices and colour of a face line from the numbers it found on the
// line without checking that they are there: a short, garbled or missing line reads past the end
// of its array. Colours, once one vertex (face) has them, are read for every later vertex (face)
// too. A face's size and indices are cast from double to size_t unchecked (undefined for a
// negative one; a huge size allocates that much). The lines are found and the numbers counted as
// CGAL does (File_scanner_OFF::scan_vertex, scan_facet): after the header's three counts, skip
// blanks and '#' lines; the rest of that line, up to a '#', is the element, its numbers read with
// CGAL's own parser.
class OffBodyChecker {
 public:
  // `in` stands right after the header's last count.
  OffBodyChecker(const std::string& path, std::ifstream& in, const OffHeader& header)
      : path_(path), in_(in), header_(header) {
    const std::string prefix = header.magic.substr(0, header.magic.size() - 3);
    colors_ = prefix.find('C') != std::string::npos;
    const bool normals = prefix.find('N') != std::string::npos,
               textures = prefix.find("ST") != std::string::npos;
    const std::size_t h = prefix.find('4') != std::string::npos ? 1 : 0;
    vertexNumbers_ = 3 + h + (normals ? 3 + h : 0) + (textures ? 2 + h : 0);
  }

  void checkVertices() {
    bool coloured = false;
    const long long nv = header_.vertices;
    for (long long v = 0; v < nv; ++v) {
      const std::string where = nextElement("vertex", v, nv);
      if (entries_.size() < vertexNumbers_)
        throw InputError(where + " has " + std::to_string(entries_.size()) + " numbers, a " +
                         header_.magic + " vertex needs at least " +
                         std::to_string(vertexNumbers_) + " (malformed or truncated)");
      checkColour(where, entries_.size() - vertexNumbers_, coloured);
    }
  }

  void checkFaces() {
    bool coloured = false;
    const long long nv = header_.vertices, nf = header_.faces;
    for (long long f = 0; f < nf; ++f) {
      const std::string where = nextElement("face", f, nf);
      const double size = entries_.empty() ? -1 : entries_[0];
      if (!(size >= 0) || size != std::floor(size) ||
          size > static_cast<double>(entries_.size()) - 1)
        throw InputError(where +
                         (entries_.empty() ? std::string(" is empty")
                                           : " declares " + std::to_string(entries_[0]) +
                                                 " vertices but lists " +
                                                 std::to_string(entries_.size() - 1) + " numbers") +
                         "; a face is its vertex count, then that many vertex indices");
      const std::size_t n = static_cast<std::size_t>(size);
      for (std::size_t j = 1; j <= n; ++j)
        if (!(entries_[j] >= 0) || entries_[j] != std::floor(entries_[j]) ||
            entries_[j] >= static_cast<double>(nv))
          throw InputError(where + ": vertex index " + std::to_string(entries_[j]) +
                           " is not one of 0.." + std::to_string(nv - 1));
      checkColour(where, entries_.size() - 1 - n, coloured);
    }
  }

 private:
  // Reads the next element line into entries_; returns "file:line: <what> k of n".
  std::string nextElement(const char* what, long long k, long long n) {
    std::string line;
    for (in_ >> std::ws; in_.peek() == '#'; in_ >> std::ws) std::getline(in_, line);
    const std::streamoff at = in_.tellg();
    if (!std::getline(in_, line))
      throw InputError(
          path_ + ": " + what + " " + std::to_string(k + 1) + " of the " + std::to_string(n) +
          " the " + header_.magic +
          " header declares is missing (truncated file, or a wrong count in the header)");
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream ls(line);
    entries_.clear();
    for (double x; ls >> CGAL::IO::iformat(x);) entries_.push_back(x);
    return path_ + ":" + std::to_string(at >= 0 ? lineOf(path_, at) : 0) + ": " + what + " " +
           std::to_string(k + 1) + " of " + std::to_string(n);
  }

  // The `extra` colour entries at the end of an element of a COFF file.
  void checkColour(const std::string& where, std::size_t extra, bool& coloured) const {
    if (!colors_) return;
    if (extra != 0 && extra != 1 && extra != 3 && extra != 4)
      throw InputError(where + " has " + std::to_string(extra) + " colour entries; a " +
                       header_.magic + " colour is 1 (colour map index), 3 or 4 numbers");
    if (extra == 0 && coloured)
      throw InputError(
          where + " has no colour while earlier ones have one; give every one a colour, or none");
    coloured = coloured || extra != 0;
    // CGAL casts a colour-map index to int and indexes its map with it (clamped above only), and
    // r, g, b to unsigned char (times 255 unless all three are integers): out of range, the
    // cast is undefined (found by fuzzing).
    const double* c = entries_.data() + (entries_.size() - extra);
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
  }

  const std::string& path_;
  std::ifstream& in_;
  const OffHeader& header_;
  bool colors_ = false;
  std::size_t vertexNumbers_ = 3;  // numbers before a vertex's colour
  std::vector<double> entries_;    // the numbers of the current element line
};

}  // namespace

void checkOffFile(const std::string& path, std::uintmax_t fileSize) {
  std::ifstream in(path, std::ios::binary);
  OffHeader header;
  if (!readOffKeyword(path, in, header.magic)) return;
  if (!readOffCounts(path, in, fileSize, header)) return;
  OffBodyChecker body(path, in, header);
  body.checkVertices();
  body.checkFaces();
}

}  // namespace softpath::geometry
