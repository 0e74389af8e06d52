// gloam: the command-line front end of the library (render, bench).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <map>

#include "common.h"
#include "json.h"

using namespace gloam;
using namespace gloam::cli;

namespace {

struct RenderArgs {
  SceneArgs scene;
  uint32_t width = 1280, height = 720;
  std::string preset = "balanced";
  std::string out = "gloam.exr";
  std::string png = "gloam.png";
  std::string aov = "all";
  std::string stats;
  bool hdr32 = false;
};

Settings makeSettings(uint32_t w, uint32_t h, const std::string& preset, bool hdr32) {
  Settings s;
  s.width = w;
  s.height = h;
  auto p = parsePreset(preset);
  if (!p) throw Error("unknown preset '" + preset + "' (known: fast, balanced, quality, reference)");
  s.preset = *p;
  s.hdr32 = hdr32;
  validate(s);
  return s;
}

void addSceneOptions(CLI::App* cmd, SceneArgs& a, bool lights) {
  cmd->add_option("--demo", a.demo, "built-in procedural scene (courtyard)");
  cmd->add_option("--scene", a.scene, "glTF 2.0 file (not implemented yet)");
  if (lights) cmd->add_option("--lights", a.lights, "coloured point lights in the demo scene");
  cmd->add_option("--camera", a.camera, "scene camera index");
}

std::string statsJson(const Context& ctx, const Settings& s, const Frame& f) {
  JsonWriter j;
  j.beginObject();
  j.value("device", ctx.deviceName()).value("driver", ctx.driverInfo());
  j.value("width", s.width).value("height", s.height);
  j.value("preset", toString(s.preset));
  j.beginArray("passes_planned");
  for (const std::string& p : f.stats.plannedPasses) j.value("", p);
  j.endArray();
  j.beginObject("passes");
  for (const PassTiming& t : f.stats.passes) j.beginObject(t.name).value("ms", t.ms).endObject();
  j.endObject();
  j.value("frame_ms", f.stats.frameMs);
  j.value("bytes_allocated", f.stats.bytesAllocated);
  j.value("scene_bytes", f.stats.sceneBytes);
  j.value("triangles", f.stats.triangles);
  j.value("draws_skipped", f.stats.drawsSkipped);
  j.beginArray("aovs");
  for (const auto& [aov, img] : f.aovs) j.value("", toString(aov));
  j.endArray();
  j.beginArray("notes");
  for (const std::string& n : f.stats.notes) j.value("", n);
  j.endArray();
  j.endObject();
  return j.str();
}

int runRender(const RenderArgs& a) {
  Settings settings = makeSettings(a.width, a.height, a.preset, a.hdr32);
  settings.aovs = parseAovList(a.aov);
  checkWritable(a.out, "--out");
  if (!a.png.empty()) checkWritable(a.png, "--png");
  if (!a.stats.empty()) checkWritable(a.stats, "--stats");
  Scene scene = loadScene(a.scene);
  Camera camera = pickCamera(scene, a.scene.camera);
  // Plan before touching the GPU, so a bad request fails fast.
  planFrame(scene.features(), settings);

  auto ctx = makeContext();
  Renderer renderer(ctx, settings);
  Frame frame = renderer.render(scene, camera);
  writeExr(a.out, frame, settings.aovs);
  if (!a.png.empty()) writePng(a.png, frame.width, frame.height, frame.ldrRgba8);
  if (!a.stats.empty()) writeText(a.stats, statsJson(*ctx, settings, frame));
  std::printf("gloam render: %s %ux%u on %s: %.2f ms GPU (", scene.name.c_str(), frame.width,
              frame.height, ctx->deviceName().c_str(), frame.stats.frameMs);
  for (size_t i = 0; i < frame.stats.passes.size(); ++i)
    std::printf("%s%s %.2f", i ? ", " : "", frame.stats.passes[i].name.c_str(),
                frame.stats.passes[i].ms);
  std::printf(") -> %s%s%s\n", a.out.c_str(), a.png.empty() ? "" : " + ", a.png.c_str());
  for (const std::string& n : frame.stats.notes) std::printf("  note: %s\n", n.c_str());
  return validationExitCode(*ctx);
}

struct BenchArgs {
  SceneArgs scene;
  uint32_t width = 1280, height = 720;
  std::string preset = "balanced";
  std::vector<uint32_t> lights{64};
  uint32_t repeats = 5;
  std::string json;
  bool hdr32 = false;
};

struct Summary {
  double median = 0, min = 0, max = 0;
};
Summary summarize(std::vector<double> v) {
  Summary s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.min = v.front();
  s.max = v.back();
  size_t n = v.size();
  s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  return s;
}

int runBench(const BenchArgs& a) {
  Settings settings = makeSettings(a.width, a.height, a.preset, a.hdr32);
  if (a.repeats == 0) throw Error("--repeats must be at least 1");
  if (!a.json.empty()) checkWritable(a.json, "--json");
  auto ctx = makeContext();
  JsonWriter j;
  j.beginObject();
  j.value("device", ctx->deviceName()).value("driver", ctx->driverInfo());
  j.beginArray("runs");
  std::printf("%-10s %6s %9s %10s %10s %12s %12s\n", "scene", "lights", "size", "frame_ms",
              "gbuffer", "preview", "bytes");
  for (uint32_t lights : a.lights) {
    SceneArgs sa = a.scene;
    sa.lights = lights;
    Scene scene = loadScene(sa);
    Camera camera = pickCamera(scene, sa.camera);
    Renderer renderer(ctx, settings);
    renderer.render(scene, camera);  // warm-up: upload, pipeline creation, first-touch
    std::vector<double> frameMs;
    std::map<std::string, std::vector<double>> passMs;
    Frame last;
    for (uint32_t r = 0; r < a.repeats; ++r) {
      last = renderer.render(scene, camera);
      frameMs.push_back(last.stats.frameMs);
      for (const PassTiming& t : last.stats.passes) passMs[t.name].push_back(t.ms);
    }
    Summary fs = summarize(frameMs);
    j.beginObject();
    j.value("scene", scene.name).value("width", a.width).value("height", a.height);
    j.value("mode", "preview").value("preset", toString(settings.preset));
    j.value("lights", lights).value("repeats", a.repeats);
    j.beginObject("frame_ms").value("median", fs.median).value("min", fs.min);
    j.value("max", fs.max).endObject();
    j.beginObject("passes");
    for (const auto& [name, v] : passMs) {
      Summary ps = summarize(v);
      j.beginObject(name).value("median_ms", ps.median).value("min_ms", ps.min);
      j.value("max_ms", ps.max).endObject();
    }
    j.endObject();
    j.beginObject("counters");
    j.value("bytes_allocated", last.stats.bytesAllocated);
    j.value("scene_bytes", last.stats.sceneBytes);
    j.value("triangles", last.stats.triangles);
    j.endObject();
    j.endObject();
    char size[32];
    std::snprintf(size, sizeof size, "%ux%u", a.width, a.height);
    std::printf("%-10s %6u %9s %10.2f %10.2f %12.2f %12llu\n", scene.name.c_str(), lights, size,
                fs.median, summarize(passMs["gbuffer"]).median,
                summarize(passMs["preview_shade"]).median,
                static_cast<unsigned long long>(last.stats.bytesAllocated));
  }
  j.endArray();
  j.endObject();
  if (!a.json.empty()) writeText(a.json, j.str());
  std::printf("(GPU ms, medians of %u repeats after one warm-up frame; %s)\n", a.repeats,
              ctx->deviceName().c_str());
  return validationExitCode(*ctx);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gloam: deferred shading and screen-space effects on Vulkan"};
  app.require_subcommand(0, 1);

  RenderArgs render;
  CLI::App* rc = app.add_subcommand("render", "render one frame to EXR (+ PNG)");
  addSceneOptions(rc, render.scene, true);
  rc->add_option("--width", render.width, "image width");
  rc->add_option("--height", render.height, "image height");
  rc->add_option("--preset", render.preset, "fast|balanced|quality|reference");
  rc->add_option("--out", render.out, "EXR output (beauty + AOV layers)");
  rc->add_option("--png", render.png, "PNG output of the tonemapped beauty ('' for none)");
  rc->add_option("--aov", render.aov, "AOV list, e.g. albedo,normal,depth, or all");
  rc->add_option("--stats", render.stats, "write passes planned and run, ms, bytes as JSON");
  rc->add_flag("--hdr32", render.hdr32, "RGBA32F HDR target (accuracy setting)");

  BenchArgs bench;
  CLI::App* bc = app.add_subcommand("bench", "GPU timings per pass (medians over repeats)");
  addSceneOptions(bc, bench.scene, false);
  bc->add_option("--width", bench.width, "image width");
  bc->add_option("--height", bench.height, "image height");
  bc->add_option("--preset", bench.preset, "fast|balanced|quality|reference");
  bc->add_option("--lights", bench.lights, "light counts, e.g. 1,16,256")->delimiter(',');
  bc->add_option("--repeats", bench.repeats, "timed frames per run");
  bc->add_option("--json", bench.json, "write results in the bench JSON schema");
  bc->add_flag("--hdr32", bench.hdr32, "RGBA32F HDR target");

  CLI11_PARSE(app, argc, argv);
  try {
    if (*bc) return runBench(bench);
    return runRender(render);  // no subcommand: render the demo scene with defaults
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gloam: error: %s\n", e.what());
    return 2;
  }
}
