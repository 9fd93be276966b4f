// Checks of a COLLADA or glTF file made before Assimp reads it (MeshChecks.h: checkSceneFile).
// Assimp 5.2 trusts what such a file declares: a count or byte length of a billion makes it
// allocate gigabytes, and a non-digit inside a COLLADA index list makes it append indices until
// memory runs out (both found by fuzzing, tests/fuzz/). Anything a file refers to is written in
// it, so every count, length, offset and index must be below the bytes that hold it.
// The scans are plain loops, not std::regex: libstdc++'s regex recurses once per character it
// matches, and a glTF's embedded data URI or a COLLADA float array of megabytes overflowed the
// stack (found under AddressSanitizer).
#include <algorithm>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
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

bool wordChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

std::size_t skipSpace(std::string_view t, std::size_t i) {
  while (i < t.size() && std::isspace(static_cast<unsigned char>(t[i]))) ++i;
  return i;
}

// Every "<key> <sep> <digits>" in text, for key among keys: `key` standing alone (no word
// character before or after it, quotes included in keys where JSON quotes them), then optional
// space, the separator, optional space, an optional opening quote (`quote`) and space, digits.
// Calls found(key, digits) for each.
template <class F>
void forEachDeclared(std::string_view text, std::initializer_list<std::string_view> keys, char sep,
                     bool quote, F&& found) {
  for (std::string_view key : keys)
    for (std::size_t at = text.find(key); at != std::string_view::npos;
         at = text.find(key, at + 1)) {
      if (at > 0 && wordChar(text[at - 1]) && wordChar(key.front())) continue;
      std::size_t i = at + key.size();
      if (i < text.size() && wordChar(text[i]) && wordChar(key.back())) continue;
      i = skipSpace(text, i);
      if (i >= text.size() || text[i] != sep) continue;
      i = skipSpace(text, i + 1);
      if (quote) {
        if (i >= text.size() || text[i] != '"') continue;
        i = skipSpace(text, i + 1);
      }
      std::size_t j = i;
      while (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j]))) ++j;
      if (j > i) found(key, text.substr(i, j - i));
    }
}

void checkDeclaredCount(const std::string& path, std::string_view key, std::string_view digits,
                        std::uintmax_t bound, const std::string& bytes) {
  if (parseCount(digits) <= bound) return;
  std::string name(key);
  if (!name.empty() && name.front() == '"') name = name.substr(1, name.size() - 2);
  throw InputError(path + ": declares " + name + " " + std::string(digits) + ", more than the " +
                   std::to_string(bound) + " " + bytes);
}

// The text of every <p>, <v>, <vcount>, <h>, <int_array> and <float_array> element: numbers
// only, and each integer of the index lists below the file's size.
void checkColladaLists(const std::string& path, std::string_view text, std::uintmax_t size) {
  static const std::string_view kTags[] = {"p", "v", "vcount", "h", "int_array", "float_array"};
  for (std::size_t lt = text.find('<'); lt != std::string_view::npos; lt = text.find('<', lt + 1)) {
    std::size_t e = lt + 1;
    while (e < text.size() && wordChar(text[e])) ++e;
    const std::string_view tag = text.substr(lt + 1, e - lt - 1);
    if (std::find(std::begin(kTags), std::end(kTags), tag) == std::end(kTags)) continue;
    if (e >= text.size() || !(text[e] == '>' || std::isspace(static_cast<unsigned char>(text[e]))))
      continue;
    const std::size_t gt = text.find('>', e);
    if (gt == std::string_view::npos) return;
    if (text[gt - 1] == '/') continue;  // an empty element
    const std::size_t next = text.find('<', gt + 1);
    if (next == std::string_view::npos) return;  // no closing tag: Assimp refuses the file
    const std::string_view body = text.substr(gt + 1, next - gt - 1);
    const bool indices = tag != "float_array";
    for (std::size_t i = 0; i < body.size();) {
      if (std::isspace(static_cast<unsigned char>(body[i]))) {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < body.size() && !std::isspace(static_cast<unsigned char>(body[j]))) ++j;
      const std::string_view word = body.substr(i, j - i);
      const bool digits = word.find_first_not_of("0123456789") == std::string_view::npos;
      const bool number = word.find_first_not_of("0123456789+-.eE") == std::string_view::npos;
      if (indices ? !digits : !number)
        throw InputError(path + ": <" + std::string(tag) + "> holds '" +
                         std::string(word.substr(0, 24)) + "', not " +
                         (indices ? "an index" : "a number"));
      if (indices && parseCount(word) > size)
        throw InputError(path + ": <" + std::string(tag) + "> holds " +
                         std::string(word.substr(0, 24)) + ", more than the file's " +
                         std::to_string(size) + " bytes can refer to");
      i = j;
    }
    lt = next - 1;
  }
}

// The bytes a glTF file's buffers can come from: its own, and those of the files its URIs name.
std::uintmax_t gltfBytes(const std::string& path, std::string_view text, std::uintmax_t size) {
  std::uintmax_t bytes = size;
  const std::string_view key = "\"uri\"";
  for (std::size_t at = text.find(key); at != std::string_view::npos; at = text.find(key, at + 1)) {
    std::size_t i = skipSpace(text, at + key.size());
    if (i >= text.size() || text[i] != ':') continue;
    i = skipSpace(text, i + 1);
    if (i >= text.size() || text[i] != '"') continue;
    const std::size_t close = text.find('"', i + 1);
    if (close == std::string_view::npos) break;
    const std::string name(text.substr(i + 1, close - i - 1));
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
    forEachDeclared(text, {"count", "stride", "offset", "set"}, '=', true,
                    [&](std::string_view key, std::string_view digits) {
                      checkDeclaredCount(path, key, digits, fileSize, "bytes of the file");
                    });
    checkColladaLists(path, text, fileSize);
    return;
  }
  const bool binary = head.rfind("glTF", 0) == 0;
  if (!binary && head.find('{') == std::string::npos) return;
  const std::string json = binary ? glbJson(path, text) : text;
  const std::uintmax_t bound = gltfBytes(path, json, fileSize);
  forEachDeclared(
      json, {"\"byteLength\"", "\"byteOffset\"", "\"byteStride\"", "\"count\"", "\"length\""}, ':',
      false, [&](std::string_view key, std::string_view digits) {
        checkDeclaredCount(path, key, digits, bound, "bytes of the file and the buffers it names");
      });
}

}  // namespace softpath::geometry
