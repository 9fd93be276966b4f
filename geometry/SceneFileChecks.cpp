// Checks of a COLLADA or glTF file made before Assimp reads it (MeshChecks.h: checkSceneFile).
// Assimp 5.2 trusts what such a file declares: a count or byte length of a billion makes it
// allocate gigabytes, and a non-digit inside a COLLADA index list makes it append indices until
// memory runs out (both found by fuzzing, tests/fuzz/). Anything a file refers to is written in
// it, so every count, length, offset and index must be below the bytes that hold it.
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <string_view>

#include "core/Error.h"
#include "geometry/MeshChecks.h"

namespace softpath::geometry {
namespace {

using core::InputError;

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::uintmax_t parseCount(std::string_view digits) {
  std::uintmax_t n = 0;
  for (char c : digits) {
    if (n > (UINTMAX_MAX - 9) / 10) return UINTMAX_MAX;
    n = 10 * n + static_cast<std::uintmax_t>(c - '0');
  }
  return n;
}

void checkDeclared(const std::string& path, const std::string& text, const std::regex& declared,
                   std::uintmax_t bound, const std::string& bytes) {
  for (std::sregex_iterator it(text.begin(), text.end(), declared), end; it != end; ++it)
    if (parseCount((*it)[2].str()) > bound)
      throw InputError(path + ": declares " + (*it)[1].str() + " " + (*it)[2].str() +
                       ", more than the " + std::to_string(bound) + " " + bytes);
}

// The text of every <p>, <v>, <vcount>, <h>, <int_array> and <float_array> element: numbers
// only, and each integer of the index lists below the file's size.
void checkColladaLists(const std::string& path, const std::string& text, std::uintmax_t size) {
  static const std::regex list(R"(<(p|v|vcount|h|int_array|float_array)(\s[^>]*)?>([^<]*)<)");
  for (std::sregex_iterator it(text.begin(), text.end(), list), end; it != end; ++it) {
    const std::string tag = (*it)[1].str(), body = (*it)[3].str();
    const bool indices = tag != "float_array";
    for (std::size_t i = 0; i < body.size();) {
      const unsigned char c = static_cast<unsigned char>(body[i]);
      if (std::isspace(c)) {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < body.size() && !std::isspace(static_cast<unsigned char>(body[j]))) ++j;
      const std::string_view word(body.data() + i, j - i);
      const bool digits = word.find_first_not_of("0123456789") == std::string_view::npos;
      const bool number = word.find_first_not_of("0123456789+-.eE") == std::string_view::npos;
      if (indices ? !digits : !number)
        throw InputError(path + ": <" + tag + "> holds '" + std::string(word.substr(0, 24)) +
                         "', not " + (indices ? "an index" : "a number"));
      if (indices && parseCount(word) > size)
        throw InputError(path + ": <" + tag + "> holds " + std::string(word.substr(0, 24)) +
                         ", more than the file's " + std::to_string(size) + " bytes can refer to");
      i = j;
    }
  }
}

// The bytes a glTF file's buffers can come from: its own, and those of the files its URIs name.
std::uintmax_t gltfBytes(const std::string& path, const std::string& text, std::uintmax_t size) {
  static const std::regex uri(R"re("uri"\s*:\s*"([^"]*)")re");
  std::uintmax_t bytes = size;
  for (std::sregex_iterator it(text.begin(), text.end(), uri), end; it != end; ++it) {
    const std::string name = (*it)[1].str();
    if (name.rfind("data:", 0) == 0 || name.find("..") != std::string::npos) continue;
    std::error_code ec;
    const auto file = std::filesystem::path(path).parent_path() / name;
    const std::uintmax_t n = std::filesystem::file_size(file, ec);
    if (!ec) bytes += n;
  }
  return bytes;
}

std::uint32_t littleEndian32(const std::string& bytes, std::size_t at) {
  std::uint32_t v = 0;
  for (int k = 3; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(bytes[at + k]);
  return v;
}

// A GLB's header and chunk lengths within the file (Assimp allocates a chunk's declared length);
// returns its JSON chunk.
std::string glbJson(const std::string& path, const std::string& bytes) {
  if (bytes.size() < 20)
    throw InputError(path + ": binary glTF shorter than its 12-byte header and a chunk header");
  const std::uint32_t length = littleEndian32(bytes, 8);
  if (length > bytes.size())
    throw InputError(path + ": binary glTF declares " + std::to_string(length) +
                     " bytes, the file has " + std::to_string(bytes.size()));
  std::string json;
  for (std::size_t at = 12; at + 8 <= length;) {
    const std::uint32_t chunk = littleEndian32(bytes, at);
    if (chunk > length - at - 8)
      throw InputError(path + ": binary glTF chunk at byte " + std::to_string(at) + " declares " +
                       std::to_string(chunk) + " bytes, past the end of the file");
    if (at == 12) json = bytes.substr(at + 8, chunk);
    at += 8 + std::size_t{chunk};
  }
  return json;
}

}  // namespace

void checkSceneFile(const std::string& path, std::uintmax_t fileSize) {
  const std::string text = readAll(path);
  const std::string head = text.substr(0, 1024);
  if (head.find("<COLLADA") != std::string::npos) {
    static const std::regex counts(R"re(\b(count|stride|offset|set)\s*=\s*"\s*([0-9]+))re");
    checkDeclared(path, text, counts, fileSize, "bytes of the file");
    checkColladaLists(path, text, fileSize);
    return;
  }
  const bool binary = head.rfind("glTF", 0) == 0;
  if (!binary && head.find('{') == std::string::npos) return;
  const std::string json = binary ? glbJson(path, text) : text;
  static const std::regex lengths(
      R"re("(byteLength|byteOffset|byteStride|count|length)"\s*:\s*([0-9]+))re");
  checkDeclared(path, json, lengths, gltfBytes(path, json, fileSize),
                "bytes of the file and the buffers it names");
}

}  // namespace softpath::geometry
