#pragma once
// The hostile-file regression corpus (docs/robustness.md), generated rather than committed:
// one small file per class of attack on Scene::loadGltf, each with the message it must give.
// Used by the unit tests (tests/unit/gltf_hostile_test.cpp), the CLI tests (through
// gloam_make_corpus, tests/corpus/run_corpus.cmake) and as fuzz seeds (tests/fuzz).
// Standard C++ only, so the clang-built fuzz project can compile it too.
#include <string>
#include <utility>
#include <vector>

namespace gloam_corpus {

struct HostileCase {
  std::string name;   // folder and file stem: <dir>/<name>/<name>.gltf (or .glb)
  std::string cls;    // parsing, budget, paths, values
  std::string file;   // the model's file name inside its folder
  std::string bytes;  // the model's contents
  // Other files in the case's folder (relative path, contents); "dir:" as the contents makes
  // a folder, "link:TARGET" a symbolic link, "fifo:" a FIFO.
  std::vector<std::pair<std::string, std::string>> extra;
  std::string expect;  // a substring of the error (or, when `loads`, of a warning)
  bool loads = false;  // the file is usable once clamped: loading succeeds with a warning
  bool tiny = false;   // asks for far more than its size: bounded by CPU and memory limits
};

// Every case. A file outside every case folder, <dir>/secret.bin (kSecretSize bytes), is the
// target of the escapes; no message may name its resolved path or its size.
std::vector<HostileCase> hostileCases();
inline constexpr size_t kSecretSize = 31337;
inline constexpr const char* kSecretName = "secret.bin";

// Writes <dir>/secret.bin and every case (special files too unless `plainFilesOnly`, for
// fuzz seeds), plus <dir>/manifest.txt: one line per case, tab-separated: the model path,
// the class, "fails"/"loads", "tiny"/"-", the expected text. Returns the number of cases.
int writeCorpus(const std::string& dir, bool plainFilesOnly = false);

// The valid one-triangle file every case starts from, its buffer a data URI (empty `uri`) or
// the given URI; `top` is appended to the top-level object, `primitive` to the primitive.
std::string triangleGltf(const std::string& top = "", const std::string& primitive = "",
                         const std::string& uri = "");
// The triangle's 44-byte buffer (positions, indices, padding).
std::string triangleBuffer();

// A valid animated file (not hostile): two boxes under a root node "spinner" whose rotation
// turns about +Y (LINEAR: 0, 90, 180 degrees at t = 0, 1, 2); box "bob" moves along a
// CUBICSPLINE translation, box "pulse" steps its scale (STEP: 1, 2, 0.5); a directional light
// and a camera at (0, 0.5, 8) looking down -Z. Keys and values: kAnimated* below.
std::string animatedGltf();
inline constexpr float kAnimatedTimes[3] = {0.0f, 1.0f, 2.0f};
// CUBICSPLINE translation of "bob": per key in-tangent, value, out-tangent.
inline constexpr float kAnimatedBob[3][3][3] = {
    {{0, 0, 0}, {1.5f, 0, 0}, {1, 0, 0}},
    {{0, 0, 1}, {1.5f, 1, 0}, {0, 0, -1}},
    {{0, 2, 0}, {1.5f, 0, 0}, {0, 0, 0}}};
inline constexpr float kAnimatedPulse[3] = {1.0f, 2.0f, 0.5f};

}  // namespace gloam_corpus
