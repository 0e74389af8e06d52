// Scene::loadGltf on hostile files (docs/robustness.md): the generated corpus
// (tests/corpus/hostile.h) fails with its messages, tiny files asking for gigabytes stop
// within one CPU second and 100 MB more memory, URIs stay in the model's folder (or allowed
// roots) and say nothing about what lies outside, and each budget total is enforced.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "corpus/hostile.h"
#include "gloam/error.hpp"
#include "gloam/exr.hpp"
#include "gloam/scene.hpp"

namespace fs = std::filesystem;
using gloam::LoadOptions;
using gloam::Scene;
using gloam_corpus::HostileCase;

namespace {

// Per process (ctest runs tests, and maybe whole suites, side by side), removed at exit.
fs::path freshDir(const std::string& name) {
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("gloam_hostile_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  static std::vector<fs::path> made;
  if (made.empty()) {
    std::atexit([] {
      std::error_code ec;
      for (const fs::path& d : made) fs::remove_all(d, ec);
    });
  }
  made.push_back(dir);
  return dir;
}

void writeFile(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
}

// The error Scene::loadGltf gives, or "" when it loads (warnings then in `loaded`).
std::string loadError(const std::string& path, const LoadOptions& options = {},
                      Scene* loaded = nullptr) {
  try {
    Scene s = Scene::loadGltf(path, options);
    if (loaded) *loaded = std::move(s);
    return "";
  } catch (const gloam::Error& e) {
    return e.what();
  }
}

bool hasWarning(const Scene& s, const std::string& part) {
  for (const std::string& w : s.warnings) {
    if (w.find(part) != std::string::npos) return true;
  }
  return false;
}

struct Corpus {
  fs::path dir;
  std::vector<HostileCase> cases = gloam_corpus::hostileCases();
  Corpus() : dir(freshDir("corpus")) { gloam_corpus::writeCorpus(dir.string()); }
  std::string path(const HostileCase& c) const { return (dir / c.name / c.file).string(); }
};

}  // namespace

TEST(HostileCorpus, EveryFileGivesItsMessage) {
  const Corpus corpus;
  const std::string secret = fs::canonical(corpus.dir / gloam_corpus::kSecretName).string();
  ASSERT_GE(corpus.cases.size(), 30u);
  for (const HostileCase& c : corpus.cases) {
    SCOPED_TRACE(c.name);
    Scene s;
    const std::string m = loadError(corpus.path(c), {}, &s);
    std::cout << "[ " << c.cls << " ] " << c.name << ": " << (m.empty() ? "loads" : m) << "\n";
    if (c.loads) {
      EXPECT_EQ(m, "");
      EXPECT_TRUE(hasWarning(s, c.expect)) << "expected a warning with '" << c.expect << "'";
      continue;
    }
    EXPECT_NE(m.find("file '" + corpus.path(c) + "'"), std::string::npos) << m;
    EXPECT_NE(m.find(c.expect), std::string::npos) << "expected '" << c.expect << "' in: " << m;
    // Nothing about the file outside: neither its resolved path nor its size.
    EXPECT_EQ(m.find(secret), std::string::npos) << m;
    EXPECT_EQ(m.find(std::to_string(gloam_corpus::kSecretSize)), std::string::npos) << m;
  }
}

// In a child process under RLIMIT_CPU = 1 s and RLIMIT_AS = what is mapped now + 100 MiB, so
// neither a long run nor a large allocation can pass unnoticed (before the budget, the 2^24
// zero-filled vertices took 110 s and 3.3 GB, and the 23000x23000 PNG header 33 s and 4 GB).
TEST(HostileCorpus, TinyFilesAskingForGigabytesStopWithinOneCpuSecondAnd100MB) {
  const Corpus corpus;
  size_t tiny = 0;
  for (const HostileCase& c : corpus.cases) {
    if (!c.tiny) continue;
    ++tiny;
    SCOPED_TRACE(c.name);
    EXPECT_LT(c.bytes.size(), 8192u) << "not a tiny file";
    std::fflush(nullptr);
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      rlimit cpu{1, 1};
      setrlimit(RLIMIT_CPU, &cpu);
#if !defined(__SANITIZE_ADDRESS__)  // ASan reserves terabytes of address space up front
      size_t mapped = 0;
      std::ifstream status("/proc/self/status");
      for (std::string line; std::getline(status, line);) {
        if (line.rfind("VmSize:", 0) == 0) mapped = std::stoul(line.substr(7)) * 1024;
      }
      rlimit as{mapped + (100u << 20), mapped + (100u << 20)};
      setrlimit(RLIMIT_AS, &as);
#endif
      int code = 0;
      try {
        Scene::loadGltf(corpus.path(c));
        code = 1;  // loaded
      } catch (const gloam::Error& e) {
        code = std::string(e.what()).find(c.expect) != std::string::npos ? 0 : 2;
      } catch (...) {
        code = 3;  // std::bad_alloc: the memory limit was reached
      }
      _exit(code);
    }
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    if (WIFSIGNALED(status)) {
      ADD_FAILURE() << "killed by signal " << WTERMSIG(status) << " ("
                    << strsignal(WTERMSIG(status)) << "): past one CPU second or out of memory";
      continue;
    }
    ASSERT_TRUE(WIFEXITED(status));
    const int code = WEXITSTATUS(status);
    EXPECT_EQ(code, 0) << (code == 1   ? "it loaded"
                           : code == 2 ? "a different error"
                                       : "ran out of memory (std::bad_alloc)");
  }
  EXPECT_GE(tiny, 4u);
}

TEST(HostileUris, TheMessageNamesOnlyTheUriWhetherTheTargetExistsOrNot) {
  const fs::path dir = freshDir("uris");
  fs::create_directories(dir / "model");
  writeFile(dir / "exists.bin", std::string(44, 'x'));
  const auto message = [&](const std::string& uri) {
    writeFile(dir / "model" / "m.gltf", gloam_corpus::triangleGltf("", "", uri));
    std::string m = loadError((dir / "model" / "m.gltf").string());
    const size_t at = m.find(uri);
    EXPECT_NE(at, std::string::npos) << m;
    if (at != std::string::npos) m.replace(at, uri.size(), "URI");
    return m;
  };
  const std::string abs = (dir / "exists.bin").string();
  for (const auto& [present, absent] : std::vector<std::pair<std::string, std::string>>{
           {"../exists.bin", "../absent.bin"},
           {abs, (dir / "absent.bin").string()},
           {"sub/../../exists.bin", "sub/../../absent.bin"}}) {
    SCOPED_TRACE(present);
    const std::string a = message(present), b = message(absent);
    EXPECT_EQ(a, b);
    EXPECT_EQ(a.find(dir.string() + "/exists"), std::string::npos) << a;
    // The file's size (44 bytes) is not told; the folder's name holds the process id, which
    // may contain "44" itself, so it is taken out first.
    std::string rest = a;
    for (size_t at; (at = rest.find(dir.string())) != std::string::npos;)
      rest.replace(at, dir.string().size(), "DIR");
    EXPECT_EQ(rest.find("44"), std::string::npos) << a;
  }
}

TEST(HostileUris, AllowedRootsLetUrisOutAndNothingElse) {
  const fs::path dir = freshDir("roots");
  fs::create_directories(dir / "model");
  fs::create_directories(dir / "shared");
  fs::create_directories(dir / "private");
  writeFile(dir / "shared" / "tri.bin", gloam_corpus::triangleBuffer());
  writeFile(dir / "private" / "tri.bin", gloam_corpus::triangleBuffer());
  fs::create_symlink("../shared/tri.bin", dir / "model" / "link.bin");
  const auto load = [&](const std::string& uri, const LoadOptions& o) {
    writeFile(dir / "model" / "m.gltf", gloam_corpus::triangleGltf("", "", uri));
    return loadError((dir / "model" / "m.gltf").string(), o);
  };
  LoadOptions shared;
  shared.allowedRoots = {(dir / "shared").string()};
  for (const std::string& uri : {std::string("../shared/tri.bin"), std::string("link.bin"),
                                 (dir / "shared/tri.bin").string()}) {
    SCOPED_TRACE(uri);
    EXPECT_NE(load(uri, {}), "");
    EXPECT_EQ(load(uri, shared), "");
  }
  // A root is not a licence for its neighbours.
  EXPECT_NE(
      load("../private/tri.bin", shared).find("leads outside the model's folder and allowed roots"),
      std::string::npos);
  EXPECT_NE(load((dir / "private/tri.bin").string(), shared).find("leads outside"),
            std::string::npos);
  LoadOptions bad;
  bad.allowedRoots = {(dir / "none").string()};
  EXPECT_NE(load("../shared/tri.bin", bad).find("is not a directory"), std::string::npos);
}

// Each total of the budget, lowered so that a small valid file passes it.
TEST(HostileBudget, EachLimitIsEnforcedWithItsName) {
  const fs::path dir = freshDir("budget");
  // A 2x2 RGBA PNG from gloam's own writer, so no image bytes live in the test.
  gloam::writePng((dir / "tex.png").string(), 2, 2, std::vector<uint8_t>(16, 200));
  const std::string textured =
      R"(,"images":[{"uri":"tex.png"}],"textures":[{"source":0}],)"
      R"("materials":[{"pbrMetallicRoughness":{"baseColorTexture":{"index":0}}}])";
  const std::string twoNodes = R"("nodes":[{"mesh":0},{"mesh":0}])";
  const std::string lights =
      R"(,"extensionsUsed":["KHR_lights_punctual"],"extensions":{"KHR_lights_punctual":)"
      R"({"lights":[{"type":"point"}]}})";
  const auto twoLights = [](std::string s) {
    const std::string l = R"({"mesh":0,"extensions":{"KHR_lights_punctual":{"light":0}}})";
    s.replace(s.find(R"("nodes":[{"mesh":0}])"), 20, R"("nodes":[)" + l + "," + l + "]");
    return s.replace(s.find(R"("scenes":[{"nodes":[0]}])"), 24, R"("scenes":[{"nodes":[0,1]}])");
  };
  const auto withTwoNodes = [&](std::string s) {
    const size_t at = s.find(R"("nodes":[{"mesh":0}])");
    s.replace(at, 20, twoNodes);
    return s.replace(s.find(R"("scenes":[{"nodes":[0]}])"), 24, R"("scenes":[{"nodes":[0,1]}])");
  };
  struct Case {
    const char* budget;
    uint64_t value;
    std::string file;
  };
  const std::string plain = gloam_corpus::triangleGltf();
  const std::vector<Case> cases = {
      {"file-bytes", 100, plain},
      {"json-bytes", 100, plain},
      {"json-depth", 5, plain},  // meshes[0].primitives[0].attributes is 6 deep
      {"json-values", 10, plain},
      {"nodes", 1, withTwoNodes(plain)},
      {"draws", 1, withTwoNodes(plain)},
      {"drawn-vertices", 5, withTwoNodes(plain)},
      {"lights", 1, twoLights(gloam_corpus::triangleGltf(lights))},
      {"vertices", 2, plain},
      {"indices", 2, plain},
      {"image-size", 1, gloam_corpus::triangleGltf(textured, R"(,"material":0)")},
      {"texels", 3, gloam_corpus::triangleGltf(textured, R"(,"material":0)")},
      {"texture-bytes", 15, gloam_corpus::triangleGltf(textured, R"(,"material":0)")},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.budget);
    writeFile(dir / "m.gltf", c.file);
    const std::string path = (dir / "m.gltf").string();
    EXPECT_EQ(loadError(path), "") << "the file itself must be valid";
    LoadOptions o;
    gloam::setBudget(o.budget, c.budget, c.value);
    const std::string m = loadError(path, o);
    EXPECT_NE(m.find("budget"), std::string::npos) << m;
    EXPECT_NE(m.find(c.budget), std::string::npos) << m;
    // One more than the file needs is enough: the limit is not off by one.
    gloam::setBudget(o.budget, c.budget, c.value + 1);
    if (std::string(c.budget) != "file-bytes" && std::string(c.budget) != "json-bytes" &&
        std::string(c.budget) != "json-values") {
      EXPECT_EQ(loadError(path, o), "") << "at " << c.value + 1;
    }
  }
  EXPECT_EQ(gloam::budgetNames().size(), 14u);
  gloam::LoadBudget b;
  EXPECT_THROW(gloam::setBudget(b, "bogus", 1), gloam::Error);
  EXPECT_THROW(gloam::setBudget(b, "vertices", 0), gloam::Error);
  gloam::setBudget(b, "vertices", 77);
  EXPECT_EQ(gloam::getBudget(b, "vertices"), 77u);
}

TEST(HostileValues, OverflowingProductsAreClampedWithAWarning) {
  const Corpus corpus;
  for (const HostileCase& c : corpus.cases) {
    if (c.name != "emissive_overflow" && c.name != "light_overflow") continue;
    SCOPED_TRACE(c.name);
    Scene s;
    ASSERT_EQ(loadError(corpus.path(c), {}, &s), "");
    for (const gloam::Material& m : s.materials) {
      const glm::vec3 e = m.emissiveFactor * m.emissiveStrength;
      EXPECT_TRUE(std::isfinite(e.x) && e.x <= 65000.0f) << e.x;
    }
    for (const gloam::Light& l : s.lights) {
      EXPECT_LE(l.intensity, 1e15f);
      EXPECT_LE(l.color.r, 1.0f);
      EXPECT_TRUE(std::isfinite(l.intensity * l.color.r));
    }
  }
  // Factors outside glTF's [0, 1] are clamped too, with a note.
  const fs::path dir = freshDir("values");
  writeFile(dir / "m.gltf",
            gloam_corpus::triangleGltf(
                R"(,"materials":[{"pbrMetallicRoughness":{"baseColorFactor":[7,0,0,1],)"
                R"("roughnessFactor":-2}}])",
                R"(,"material":0)"));
  Scene s;
  ASSERT_EQ(loadError((dir / "m.gltf").string(), {}, &s), "");
  EXPECT_EQ(s.materials[0].baseColorFactor.r, 1.0f);
  EXPECT_EQ(s.materials[0].roughness, 0.0f);
  EXPECT_TRUE(hasWarning(s, "baseColorFactor[0] 7 is outside [0, 1]; clamped"));
  EXPECT_TRUE(hasWarning(s, "roughnessFactor -2 is outside [0, 1]; clamped"));
}

TEST(HostileStructure, RepeatedRootsAndLongChainsStayLinear) {
  // A chain of 200,000 nodes and a root list naming its deepest node 200,000 times: the old
  // cycle check walked every ancestor per repeat (quadratic); now one warning, linear time.
  const size_t n = 200000;
  std::string nodes;
  for (size_t i = 0; i < n; ++i) {
    nodes += std::string(i ? "," : "") +
             (i + 1 < n ? R"({"children":[)" + std::to_string(i + 1) + "]}" : R"({"mesh":0})");
  }
  std::string roots = "0";
  for (size_t i = 0; i < n; ++i) roots += "," + std::to_string(n - 1);
  std::string f = gloam_corpus::triangleGltf();
  f.replace(f.find(R"("nodes":[{"mesh":0}])"), 20, R"("nodes":[)" + nodes + "]");
  f.replace(f.find(R"("scenes":[{"nodes":[0]}])"), 24, R"("scenes":[{"nodes":[)" + roots + "]}]");
  const fs::path dir = freshDir("structure");
  writeFile(dir / "m.gltf", f);
  Scene s;
  ASSERT_EQ(loadError((dir / "m.gltf").string(), {}, &s), "");
  EXPECT_EQ(s.draws.size(), 1u);
  size_t reached = 0;
  for (const std::string& w : s.warnings) reached += w.find("reached twice") != std::string::npos;
  EXPECT_EQ(reached, 1u);
}
