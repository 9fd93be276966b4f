// Checks of a PLY file made before CGAL's PLY reader sees it (MeshChecks.h: checkPlyFile).
#include <CGAL/IO/PLY/PLY_reader.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/Error.h"
#include "geometry/MeshChecks.h"

namespace softpath::geometry {
namespace {

using core::InputError;

struct PlyProperty {
  std::string type, size_type, name;  // size_type is set for a list
};
struct PlyElement {
  std::string name;
  long long count;
  std::vector<PlyProperty> properties;
};
struct PlyHeader {
  int format = -1;  // CGAL's codes: 0 ASCII, 1 binary little endian, 2 binary big endian
  std::vector<PlyElement> elements;
  long double minBytes = 0;  // the least the declared elements take in the file
  long long total = 0;       // elements declared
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

// Reads the header the way CGAL does, refusing what CGAL's reader would take unchecked. CGAL reads
// header lines up to end_header or the end of the file, whichever comes first, and then the
// declared elements from a failed stream, sizing a list from an uninitialised count.
class PlyHeaderReader {
 public:
  PlyHeaderReader(const std::string& path, std::ifstream& in) : path_(path), in_(in) {}

  // False when CGAL refuses the file itself (not "ply", or an unknown format).
  bool read(PlyHeader& header) {
    std::string line;
    // CGAL takes the first word of the first line, leading blanks skipped (a tab before "ply"
    // otherwise let a file past these checks: found by fuzzing).
    std::string magic;
    if (!std::getline(in_, line) || !(std::istringstream(line) >> magic) || magic != "ply")
      return false;
    bool ended = false;
    int n = 0;
    for (; std::getline(in_, line); ++n) {
      std::istringstream ls(line);
      std::string kw;
      ls >> kw;
      if (n == 0) {  // CGAL takes the format from the second word of the second line
        std::string fmt;
        ls >> fmt;
        header.format = fmt == "ascii"                  ? 0
                        : fmt == "binary_little_endian" ? 1
                        : fmt == "binary_big_endian"    ? 2
                                                        : -1;
        if (header.format < 0) return false;  // CGAL refuses it
      } else if (kw == "element") {
        if (!openElement(ls, n, header)) return false;
      } else if (kw == "property") {
        addProperty(ls, n, header);
      } else if (kw == "end_header") {
        ended = true;
        break;
      }
    }
    if (!ended)
      throw InputError(path_ + ": PLY header has no end_header line (truncated or corrupt)");
    checkColors(n + 1, header);
    closeElement(header);
    return true;
  }

 private:
  void checkColors(int n, const PlyHeader& header) const {
    if (colorTypes_.count("uchar") && colorTypes_.size() > 1)
      throw InputError(
          path_ + ":" + std::to_string(n + 1) + ": PLY element '" + header.elements.back().name +
          "' mixes colour channel types; declare red, green and blue all uchar (or none)");
  }

  void closeElement(PlyHeader& header) const {
    header.minBytes += static_cast<long double>(count_) * std::max(props_, 1);
    header.total += count_;
  }

  bool openElement(std::istringstream& ls, int n, PlyHeader& header) {
    closeElement(header);
    std::string name;
    count_ = 0;
    props_ = 0;
    if (!(ls >> name >> count_)) return false;
    if (count_ < 0 || count_ > (1LL << 40))
      throw InputError(path_ + ": invalid element count in PLY header");
    header.elements.push_back({name, count_, {}});
    checkColors(n, header);
    colorTypes_.clear();
    return true;
  }

  void addProperty(std::istringstream& ls, int n, PlyHeader& header) {
    // CGAL's reader adds the property to the last element without checking there is one.
    if (header.elements.empty())
      throw InputError(path_ + ":" + std::to_string(n + 2) +
                       ": PLY header has a property before any element");
    ++props_;
    PlyProperty p;
    ls >> p.type;
    if (p.type == "list") ls >> p.size_type >> p.type;
    ls >> p.name;
    header.elements.back().properties.push_back(p);
    // CGAL reads vertex coordinates as float or double without checking the declared type
    // (a null dereference otherwise), and a colour channel as uint8 once one of them is.
    const std::string& name = p.name;
    const std::string& type = p.type;
    const std::string& element = header.elements.back().name;
    if (element == "vertex" || element == "vertices") {
      if ((name == "x" || name == "y" || name == "z") &&
          (!p.size_type.empty() || !isPlyFloatType(type)))
        throw InputError(path_ + ":" + std::to_string(n + 2) + ": PLY vertex coordinate '" + name +
                         "' is declared " + (p.size_type.empty() ? type : "a list") +
                         "; it must be float or double");
    }
    static const std::set<std::string> channels = {"red", "green", "blue", "r", "g", "b"};
    if (channels.count(name)) colorTypes_.insert(type == "uint8" ? "uchar" : type);
  }

  const std::string& path_;
  std::ifstream& in_;
  long long count_ = 0;               // of the current element
  int props_ = 0;                     // properties of the current element
  std::set<std::string> colorTypes_;  // declared types of the current element's colour channels
};

// CGAL's PLY reader sizes each list from the count read in front of it before checking that the
// read worked: a huge or negative count, or one read past the end of the file (an uninitialised
// value), allocates without bound (found by fuzzing: 4.7 GB). Walk the body with CGAL's own value
// reader and bound every list by the bytes left in the file.
void checkPlyBody(const std::string& path, std::istream& in, const PlyHeader& header,
                  std::uintmax_t fileSize) {
  const int format = header.format;
  const CGAL::IO::internal::PLY_read_typed_number<std::uint8_t> reader(
      "", static_cast<std::size_t>(format));
  for (const PlyElement& e : header.elements) {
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

}  // namespace

void checkPlyFile(const std::string& path, std::uintmax_t fileSize) {
  std::ifstream in(path, std::ios::binary);
  PlyHeader header;
  if (!PlyHeaderReader(path, in).read(header)) return;
  // The reader loops over the declared counts. Each property takes at least one byte (binary
  // uchar) or two (ASCII digit + space), and an element without properties is still one vertex
  // or face per count.
  if (header.minBytes > static_cast<long double>(fileSize))
    throwCountsBeyondFile(path, std::to_string(header.total) + " elements", fileSize);
  checkPlyBody(path, in, header, fileSize);
}

}  // namespace softpath::geometry
