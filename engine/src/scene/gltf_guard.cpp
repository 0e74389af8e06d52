// Checks that run before tinygltf parses anything (see gltf_guard.h), and the load budget's
// bookkeeping (docs/robustness.md).
#include "scene/gltf_guard.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "gloam/error.hpp"

namespace gloam {

namespace {

using Field = uint64_t LoadBudget::*;
constexpr std::array<std::pair<std::string_view, Field>, 14> kBudgetFields = {{
    {"file-bytes", &LoadBudget::fileBytes},
    {"json-bytes", &LoadBudget::jsonBytes},
    {"json-depth", &LoadBudget::jsonDepth},
    {"json-values", &LoadBudget::jsonValues},
    {"nodes", &LoadBudget::nodes},
    {"draws", &LoadBudget::draws},
    {"lights", &LoadBudget::lights},
    {"vertices", &LoadBudget::vertices},
    {"indices", &LoadBudget::indices},
    {"zero-filled", &LoadBudget::zeroFilled},
    {"drawn-vertices", &LoadBudget::drawnVertices},
    {"image-size", &LoadBudget::imageSize},
    {"texels", &LoadBudget::texels},
    {"texture-bytes", &LoadBudget::textureBytes},
}};

Field fieldOf(std::string_view name) {
  for (const auto& [n, f] : kBudgetFields) {
    if (n == name) return f;
  }
  std::string known;
  for (std::string_view n : budgetNames()) known += (known.empty() ? "" : ", ") + std::string(n);
  throw Error("unknown load budget '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace

const std::vector<std::string_view>& budgetNames() {
  static const std::vector<std::string_view> names = [] {
    std::vector<std::string_view> v;
    for (const auto& field : kBudgetFields) v.push_back(field.first);
    return v;
  }();
  return names;
}

void setBudget(LoadBudget& budget, std::string_view name, uint64_t value) {
  const Field f = fieldOf(name);
  if (value == 0) throw Error("load budget '" + std::string(name) + "' must be at least 1");
  budget.*f = value;
}

uint64_t getBudget(const LoadBudget& budget, std::string_view name) {
  return budget.*fieldOf(name);
}

namespace gltf {

using std::to_string;

bool Context::tryCharge(uint64_t& use, uint64_t amount, uint64_t limit, const char* name,
                        const std::string& what, std::string& why) const {
  if (amount <= limit && use <= limit - amount) {
    use += amount;
    return true;
  }
  why = what + " needs " + to_string(amount) + " " + name + " with " + to_string(use) +
        " used so far, past the load budget of " + to_string(limit) +
        " (raise it with LoadOptions::budget, or gloam --budget " + name + "=N)";
  return false;
}

void Context::charge(uint64_t& use, uint64_t amount, uint64_t limit, const char* name,
                     const std::string& what) const {
  std::string why;
  if (!tryCharge(use, amount, limit, name, what, why)) fail(why);
}

void Context::finishWarnings() const {
  if (suppressed > 0 && warnings) {
    warnings->push_back("... and " + to_string(suppressed) + " more warnings");
  }
  suppressed = 0;
}

// ---- JSON

namespace {

// Keys whose number value is a glTF id or a count (spec 3.x: glTFid and the byte/element
// counts are integers >= 0). `children`, `nodes` and `joints` hold arrays of ids;
// `attributes` objects (and each object of `targets`) map semantics to accessor ids.
bool isIdKey(std::string_view k) {
  static constexpr std::string_view keys[] = {"bufferView", "buffer",
                                              "indices",    "material",
                                              "mesh",       "camera",
                                              "skin",       "skeleton",
                                              "source",     "sampler",
                                              "index",      "scene",
                                              "node",       "input",
                                              "output",     "light",
                                              "texCoord",   "byteOffset",
                                              "byteStride", "byteLength",
                                              "count",      "inverseBindMatrices"};
  return std::find(std::begin(keys), std::end(keys), k) != std::end(keys);
}
bool isIdArrayKey(std::string_view k) {
  return k == "children" || k == "nodes" || k == "joints";
}

struct Frame {
  bool object = false;
  bool extras = false;     // inside an `extras` value: application data, never interpreted
  bool expectKey = false;  // object: the next string is a key
  std::string key;         // object: the last key read
  uint64_t index = 0;      // array: the element being read
};

// "meshes[0].primitives[0].indices"; long paths are cut after `parts` steps.
std::string pathOf(const std::vector<Frame>& stack, size_t parts = 12) {
  std::string p;
  for (size_t i = 0; i < stack.size(); ++i) {
    if (i == parts) return p + "...";
    const Frame& f = stack[i];
    if (f.object) {
      if (!f.key.empty()) p += (p.empty() ? "" : ".") + f.key;
    } else {
      p += "[" + to_string(f.index) + "]";
    }
  }
  return p.empty() ? "the top level" : p;
}

// A key as nlohmann will see it, so that "ind\u0069ces" is checked like "indices". Only
// ASCII matters for the comparison; anything else becomes '?'.
std::string unescapeKey(std::string_view raw) {
  if (raw.find('\\') == std::string_view::npos) return std::string(raw);
  std::string out;
  for (size_t i = 0; i < raw.size(); ++i) {
    if (raw[i] != '\\' || i + 1 >= raw.size()) {
      out += raw[i];
      continue;
    }
    const char e = raw[++i];
    if (e != 'u') {
      out += e == '"' || e == '\\' || e == '/' ? e : '?';
      continue;
    }
    unsigned v = 0;
    bool hex = i + 4 < raw.size();
    for (size_t k = 1; hex && k <= 4; ++k) {
      const char h = raw[i + k];
      const int d = h >= '0' && h <= '9'   ? h - '0'
                    : h >= 'a' && h <= 'f' ? h - 'a' + 10
                    : h >= 'A' && h <= 'F' ? h - 'A' + 10
                                           : -1;
      hex = d >= 0;
      v = v * 16 + unsigned(std::max(d, 0));
    }
    out += hex && v < 0x80 ? char(v) : '?';
    if (hex) i += 4;
  }
  return out;
}

bool isNumberChar(char c) {
  return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E';
}

}  // namespace

void scanJson(const Context& ctx, std::string_view j) {
  const LoadBudget& b = ctx.budget;
  if (j.size() > b.jsonBytes) {
    ctx.fail("the JSON is " + to_string(j.size()) + " bytes, past the load budget of " +
             to_string(b.jsonBytes) + " (raise it with LoadOptions::budget, or gloam --budget " +
             "json-bytes=N)");
  }
  std::vector<Frame> stack;
  stack.reserve(size_t(std::min<uint64_t>(b.jsonDepth, 256)) + 1);
  uint64_t values = 0;
  const auto value = [&] {
    if (++values > b.jsonValues) {
      ctx.fail("the JSON holds more than " + to_string(b.jsonValues) + " values (at " +
               pathOf(stack) +
               "), past the load budget (raise it with LoadOptions::budget, or gloam --budget " +
               "json-values=N)");
    }
  };
  // Whether the number about to be read is a glTF id or count.
  const auto idContext = [&] {
    if (stack.empty() || stack.back().extras) return false;
    const size_t n = stack.size();
    const Frame& f = stack[n - 1];
    if (!f.object) return n >= 2 && stack[n - 2].object && isIdArrayKey(stack[n - 2].key);
    if (isIdKey(f.key)) return true;
    if (n >= 2 && stack[n - 2].object && stack[n - 2].key == "attributes") return true;
    return n >= 3 && !stack[n - 2].object && stack[n - 3].object && stack[n - 3].key == "targets";
  };

  const size_t n = j.size();
  size_t i = 0;
  while (i < n) {
    const char c = j[i];
    if (c == '{' || c == '[') {
      value();
      Frame f;
      f.object = c == '{';
      f.expectKey = f.object;
      if (!stack.empty()) {
        const Frame& parent = stack.back();
        f.extras = parent.extras || (parent.object && parent.key == "extras");
      }
      stack.push_back(std::move(f));
      if (stack.size() > b.jsonDepth) {
        ctx.fail("the JSON nests deeper than " + to_string(b.jsonDepth) + " levels (at byte " +
                 to_string(i) + ", in " + pathOf(stack, 8) +
                 "), past the load budget (raise it with LoadOptions::budget, or gloam --budget " +
                 "json-depth=N)");
      }
      ++i;
    } else if (c == '}' || c == ']') {
      if (!stack.empty()) stack.pop_back();
      ++i;
    } else if (c == ',') {
      if (!stack.empty()) {
        Frame& f = stack.back();
        if (f.object) {
          f.expectKey = true;
        } else {
          ++f.index;
        }
      }
      ++i;
    } else if (c == '"') {
      const size_t start = ++i;
      while (i < n && j[i] != '"') i += j[i] == '\\' ? 2 : 1;
      if (i >= n) return;  // unterminated: tinygltf's parser reports it
      const std::string_view text = j.substr(start, i - start);
      ++i;
      if (!stack.empty() && stack.back().object && stack.back().expectKey) {
        stack.back().key = unescapeKey(text);
        stack.back().expectKey = false;
      } else {
        value();
      }
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      const size_t start = i;
      while (i < n && isNumberChar(j[i])) ++i;
      value();
      const std::string_view token = j.substr(start, i - start);
      if (idContext() && token.find_first_not_of("0123456789") != std::string_view::npos) {
        ctx.fail(pathOf(stack) + " is " + std::string(token.substr(0, 32)) +
                 ": glTF ids and counts are non-negative integers");
      }
    } else if (c >= 'a' && c <= 'z') {
      while (i < n && j[i] >= 'a' && j[i] <= 'z') ++i;
      value();
    } else {
      ++i;  // white space and ':' (anything else is tinygltf's parser's to reject)
    }
  }
}

// ---- GLB

namespace {

uint32_t u32(std::string_view s, size_t at) {
  uint32_t v;
  std::memcpy(&v, s.data() + at, 4);
  return v;  // GLB is little-endian, like every machine this builds for
}
constexpr uint32_t kChunkJson = 0x4E4F534A, kChunkBin = 0x004E4942;

}  // namespace

std::string_view checkGlb(const Context& ctx, std::string_view file) {
  const size_t size = file.size();
  if (size < 12) ctx.fail("GLB: " + to_string(size) + " bytes, shorter than the 12-byte header");
  if (file.substr(0, 4) != "glTF") ctx.fail("GLB: bad magic (expected 'glTF')");
  const uint32_t version = u32(file, 4);
  if (version != 2) ctx.fail("GLB version " + to_string(version) + " is not 2 (glTF 2.0)");
  const uint32_t length = u32(file, 8);
  if (length != size) {
    ctx.fail("GLB: the header's length is " + to_string(length) + " bytes but the file has " +
             to_string(size));
  }
  std::string_view json;
  bool bin = false;
  size_t chunk = 0;
  for (size_t at = 12; at < size; ++chunk) {
    const std::string where = "GLB chunk " + to_string(chunk) + " (at byte " + to_string(at) + ")";
    if (size - at < 8) ctx.fail(where + ": " + to_string(size - at) + " bytes, not a chunk header");
    const uint32_t len = u32(file, at), type = u32(file, at + 4);
    if (len % 4 != 0) ctx.fail(where + ": length " + to_string(len) + " is not a multiple of 4");
    if (len > size - at - 8) {
      ctx.fail(where + ": length " + to_string(len) + " runs past the end of the file");
    }
    if (chunk == 0) {
      if (type != kChunkJson) ctx.fail(where + ": the first chunk must be JSON");
      if (len == 0) ctx.fail(where + ": the JSON chunk is empty");
      json = file.substr(at + 8, len);
    } else if (type == kChunkJson) {
      ctx.fail(where + ": a second JSON chunk");
    } else if (type == kChunkBin) {
      if (bin) ctx.fail(where + ": a second BIN chunk (a GLB has at most one)");
      if (chunk != 1) ctx.fail(where + ": the BIN chunk must directly follow the JSON chunk");
      bin = true;
    }  // other chunk types: ignored, as the spec asks
    at += 8 + size_t(len);
  }
  if (chunk == 0) ctx.fail("GLB: no JSON chunk");
  return json;
}

// ---- Image headers

namespace {

uint32_t be16(const unsigned char* p) {
  return uint32_t(p[0]) << 8 | p[1];
}
uint32_t be32(const unsigned char* p) {
  return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | p[3];
}

bool pngHeader(const unsigned char* b, size_t size, ImageHeader& out, std::string& why) {
  // Signature, then IHDR first (PNG 1.2 section 11.2.2): length 13, width, height, depth.
  if (size < 8 + 8 + 13 || std::memcmp(b + 12, "IHDR", 4) != 0) {
    why = "PNG without an IHDR header";
    return false;
  }
  out.format = "PNG";
  out.width = be32(b + 16);
  out.height = be32(b + 20);
  out.bits = b[24] == 16 ? 16 : 8;
  return true;
}

bool jpegHeader(const unsigned char* b, size_t size, ImageHeader& out, std::string& why) {
  out.format = "JPEG";
  size_t i = 2;
  while (i + 1 < size) {
    if (b[i] != 0xFF) break;
    while (i < size && b[i] == 0xFF) ++i;  // fill bytes
    if (i >= size) break;
    const unsigned char m = b[i++];
    if (m == 0x01 || (m >= 0xD0 && m <= 0xD8)) continue;  // markers without a length
    if (m == 0xD9 || m == 0xDA) break;                    // end of image, start of scan
    if (i + 2 > size) break;
    const uint32_t len = be16(b + i);
    if (len < 2) break;
    // SOF0..SOF15 carry the frame size; C4 (DHT), C8 (JPG) and CC (DAC) are not frames.
    if (m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC) {
      if (len < 8 || i + 8 > size) break;
      out.height = be16(b + i + 3);
      out.width = be16(b + i + 5);
      out.bits = 8;
      return true;
    }
    i += len;
  }
  why = "JPEG without a frame header before its image data";
  return false;
}

}  // namespace

bool readImageHeader(const unsigned char* bytes, size_t size, ImageHeader& out, std::string& why) {
  static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (size >= 8 && std::memcmp(bytes, kPng, 8) == 0) return pngHeader(bytes, size, out, why);
  if (size >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF) {
    return jpegHeader(bytes, size, out, why);
  }
  why = "neither PNG nor JPEG (the image formats of glTF 2.0)";
  return false;
}

}  // namespace gltf
}  // namespace gloam
