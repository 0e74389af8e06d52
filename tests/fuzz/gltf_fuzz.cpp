// libFuzzer target for the glTF loader: every input must either load or throw gloam::Error
// (never crash, hang, leak, trip a sanitizer or allocate past the budget). The loader reads
// files, so the input is written as model.gltf (or .glb by its magic) into a folder that also
// holds what URIs may name: a valid buffer, a folder, a FIFO and a link to a file outside.
//
// Structure-aware mutations (LLVMFuzzerCustomMutator) complement libFuzzer's byte-level
// ones, because random bytes rarely make the inputs that broke the loader: a number becomes
// a deeply nested array (15,000 levels crashed tinygltf), a huge or negative count or id, and
// a string becomes a path trick (`..`, absolute, `.`, %-escapes, the link).
#include <sys/stat.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "corpus/hostile.h"
#include "gloam/error.hpp"
#include "gloam/scene.hpp"

extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t maxSize);

namespace {

namespace fs = std::filesystem;

fs::path folder() {
  static const fs::path dir =
      fs::temp_directory_path() / ("gloam_fuzz_" + std::to_string(getpid()));
  return dir;
}

// A budget at about a sixteenth of the defaults, with -malloc_limit_mb=256 in run_fuzz.cmake:
// within it no single allocation comes near 256 MB, so one that does is a way around it.
gloam::LoadOptions fuzzOptions() {
  gloam::LoadOptions o;
  o.budget.vertices = 1u << 20;
  o.budget.indices = 4u << 20;
  o.budget.drawnVertices = 16u << 20;
  o.budget.texels = 16u << 20;
  o.budget.textureBytes = 64u << 20;
  return o;
}

// Number and string tokens of a JSON text (outside strings, by a scan that needs no validity).
struct Token {
  size_t begin, end;
  bool string;
};
std::vector<Token> tokens(const uint8_t* d, size_t n) {
  std::vector<Token> t;
  for (size_t i = 0; i < n;) {
    if (d[i] == '"') {
      const size_t b = ++i;
      while (i < n && d[i] != '"') i += d[i] == '\\' ? 2 : 1;
      if (i >= n) break;
      t.push_back({b, i, true});
      ++i;
    } else if (d[i] == '-' || (d[i] >= '0' && d[i] <= '9')) {
      const size_t b = i;
      while (i < n && (std::strchr("+-.eE", d[i]) || (d[i] >= '0' && d[i] <= '9'))) ++i;
      t.push_back({b, i, false});
    } else {
      ++i;
    }
  }
  return t;
}

size_t replace(uint8_t* d, size_t n, size_t maxSize, const Token& t, const std::string& with) {
  const size_t len = t.end - t.begin;
  if (n - len + with.size() > maxSize) return 0;
  std::memmove(d + t.begin + with.size(), d + t.end, n - t.end);
  std::memcpy(d + t.begin, with.data(), with.size());
  return n - len + with.size();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const fs::path dir = folder();
  fs::remove_all(dir);
  fs::create_directories(dir / "model" / "sub");
  std::ofstream(dir / "model" / "tri.bin", std::ios::binary) << gloam_corpus::triangleBuffer();
  std::ofstream(dir / "secret.bin", std::ios::binary) << std::string(4096, 'S');
  fs::create_symlink("../secret.bin", dir / "model" / "link.bin");
  ::mkfifo((dir / "model" / "pipe").c_str(), 0600);
  std::atexit([] {
    std::error_code ec;
    fs::remove_all(folder(), ec);
  });
  return 0;
}

extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t maxSize,
                                          unsigned int seed) {
  std::minstd_rand rng(seed);
  const unsigned kind = rng() % 8;
  if (kind < 5 || size < 2 || (data[0] != '{' && data[0] != ' ')) {
    return LLVMFuzzerMutate(data, size, maxSize);  // byte-level, and everything binary
  }
  const std::vector<Token> all = tokens(data, size);
  std::vector<Token> pick;
  for (const Token& t : all) {
    if (t.string == (kind == 7)) pick.push_back(t);
  }
  if (pick.empty()) return LLVMFuzzerMutate(data, size, maxSize);
  const Token& t = pick[rng() % pick.size()];
  std::string with;
  if (kind == 5) {  // a number nested deep in arrays
    static const size_t depths[] = {63, 64, 65, 200, 15000};
    const size_t depth = depths[rng() % 5];
    with = std::string(depth, '[') + "0" + std::string(depth, ']');
  } else if (kind == 6) {  // a count or id at or past every limit
    static const char* numbers[] = {
        "-1",       "-0",         "1.5",        "1e400",  "16777215",
        "16777216", "2147483647", "4294967295", "262145", "9223372036854775807",
        "65537",    "0"};
    with = numbers[rng() % (sizeof numbers / sizeof *numbers)];
  } else {  // a path trick
    static const char* paths[] = {"../secret.bin",
                                  "%2e%2e/secret.bin",
                                  "/etc/passwd",
                                  ".",
                                  "..",
                                  "sub",
                                  "pipe",
                                  "link.bin",
                                  "tri.bin",
                                  "sub/../../secret.bin",
                                  "",
                                  "ind\\u0069ces"};
    with = paths[rng() % (sizeof paths / sizeof *paths)];
  }
  const size_t n = replace(data, size, maxSize, t, with);
  return n ? n : LLVMFuzzerMutate(data, size, maxSize);
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bool glb =
      size >= 4 && data[0] == 'g' && data[1] == 'l' && data[2] == 'T' && data[3] == 'F';
  const fs::path path = folder() / "model" / (glb ? "model.glb" : "model.gltf");
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  } else {
    return 0;
  }
  static const gloam::LoadOptions options = fuzzOptions();
  try {
    gloam::Scene s = gloam::Scene::loadGltf(path.string(), options);
    (void)s.triangleCount();
  } catch (const gloam::Error&) {
    // Expected for malformed input: a clear message, no crash.
  }
  std::remove(path.c_str());
  return 0;
}
