#include "graph_output.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "common.h"

extern char** environ;

namespace gloam::cli {

namespace fs = std::filesystem;

namespace {

// Temp file in the target's folder, renamed over the target once complete.
void writeBytes(const std::string& path, const std::string& bytes) {
  const fs::path target(path);
  const fs::path tmp = target.parent_path() / ("." + target.filename().string() + ".tmp");
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f.write(bytes.data(), std::streamsize(bytes.size()));
    f.flush();
    if (!f) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw Error("cannot write '" + path + "'");
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error("cannot write '" + path + "': " + ec.message());
  }
}

}  // namespace

void writeFrameGraph(const Renderer& renderer, const std::string& path) {
  const std::string dot = renderer.frameGraphDot();
  if (fs::path(path).extension() == ".dot") {
    writeBytes(path, dot);
    return;
  }
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string base = (dir / ("." + target.filename().string())).string();
  const std::string dotFile = base + ".dot.tmp", svgFile = base + ".svg.tmp";
  writeBytes(dotFile, dot);
  std::vector<std::string> args{"dot", "-Tsvg", dotFile, "-o", svgFile};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  int status = 0;
  const int spawned = posix_spawnp(&pid, "dot", nullptr, nullptr, argv.data(), environ);
  if (spawned == 0) waitpid(pid, &status, 0);
  std::error_code ec;
  fs::remove(dotFile, ec);
  if (spawned != 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    fs::remove(svgFile, ec);
    throw Error("--graph '" + path + "': Graphviz 'dot' " +
                (spawned != 0
                     ? std::string("was not found (install graphviz, or write a .dot file)")
                     : std::string("failed")));
  }
  fs::rename(svgFile, target, ec);
  if (ec) {
    fs::remove(svgFile, ec);
    throw Error("--graph '" + path + "': cannot write: " + ec.message());
  }
}

void loadCache(Context& ctx, const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return;  // first run: saved after the frame
  std::ifstream f(path, std::ios::binary);
  std::vector<uint8_t> data((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const std::string why = ctx.loadPipelineCache(data);
  if (!why.empty())
    std::fprintf(stderr, "gloam: note: --pipeline-cache '%s' not used: %s\n", path.c_str(),
                 why.c_str());
}

void saveCache(const Context& ctx, const std::string& path) {
  const std::vector<uint8_t> data = ctx.pipelineCacheData();
  writeBytes(path, std::string(data.begin(), data.end()));
}

}  // namespace gloam::cli
