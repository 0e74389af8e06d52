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
#include "gloam/output.hpp"

extern char** environ;

namespace gloam::cli {

namespace fs = std::filesystem;

void writeFrameGraph(const Renderer& renderer, const std::string& path) {
  const std::string dot = renderer.frameGraphDot();
  if (fs::path(path).extension() == ".dot") {
    writeFileAtomically(path, dot, "frame graph");
    return;
  }
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string base = (dir / ("." + target.filename().string())).string();
  // Graphviz reads a DOT file and writes the SVG next to the target; the SVG is renamed over
  // the target only once it is complete, and both temporary files are ours to remove.
  const std::string dotFile = base + ".dot.tmp", svgFile = base + ".svg.tmp";
  writeFileAtomically(dotFile, dot, "frame graph");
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
  writeFileAtomically(path,
                      std::string_view(reinterpret_cast<const char*>(data.data()), data.size()),
                      "pipeline cache");
}

}  // namespace gloam::cli
