// gloam: the command-line front end of the library (render, bench).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "common.h"
#include "json.h"

using namespace gloam;
using namespace gloam::cli;

namespace {

struct LightingArgs {
  uint32_t tileSize = 16;
  uint32_t tileCapacity = 256;
  float exposure = 1.0f;
};

struct RenderArgs {
  SceneArgs scene;
  LightingArgs lighting;
  std::string mode = "tiled";
  uint32_t width = 1280, height = 720;
  std::string preset = "balanced";
  std::string out = "gloam.exr";
  std::string png = "gloam.png";
  std::string aov = "all";
  std::string stats;
  bool hdr32 = false;
};

Settings makeSettings(uint32_t w, uint32_t h, const std::string& preset, bool hdr32,
                      const LightingArgs& l) {
  Settings s;
  s.width = w;
  s.height = h;
  auto p = parsePreset(preset);
  if (!p) throw Error("unknown preset '" + preset + "' (known: fast, balanced, quality, reference)");
  s.preset = *p;
  s.hdr32 = hdr32;
  s.tileSize = l.tileSize;
  s.tileCapacity = l.tileCapacity;
  s.exposure = l.exposure;
  validate(s);
  return s;
}

LightingMode parseMode(const std::string& name) {
  auto m = parseLightingMode(name);
  if (!m) throw Error("unknown mode '" + name + "' (known: forward, deferred, tiled)");
  return *m;
}

void addLightingOptions(CLI::App* cmd, LightingArgs& l) {
  cmd->add_option("--tile-size", l.tileSize, "light culling tile size: 8, 16 or 32");
  cmd->add_option("--tile-capacity", l.tileCapacity, "lights per tile list (overflow is counted)");
  cmd->add_option("--exposure", l.exposure, "linear exposure before the tonemap curve");
}

// Overflowing tile lists drop lights: never silently.
void reportOverflow(const Frame& f) {
  if (f.tiles.overflowTiles == 0) return;
  std::fprintf(stderr,
               "gloam: warning: %u tiles overflowed their %u-light lists (%u light-tile pairs "
               "dropped, up to %u lights wanted); raise --tile-capacity\n",
               f.tiles.overflowTiles, f.tiles.capacity, f.tiles.droppedPairs, f.tiles.maxWanted);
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
  j.value("preset", toString(s.preset)).value("mode", toString(s.mode));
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
  j.beginObject("counters");
  for (const auto& [name, v] : f.stats.counters) j.value(name, v);
  j.endObject();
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
  Settings settings = makeSettings(a.width, a.height, a.preset, a.hdr32, a.lighting);
  settings.mode = parseMode(a.mode);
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
  reportOverflow(frame);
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
  LightingArgs lighting;
  uint32_t width = 1280, height = 720;
  std::string preset = "balanced";
  std::vector<std::string> modes{"tiled"};
  std::vector<uint32_t> lights{64};
  uint32_t repeats = 5;
  std::string json;
  bool hdr32 = false;
  bool reference = false;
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

// rgb_rmse_vs_forward (DESIGN.md §3): RMSE of (image - forward) over the RMS of forward,
// on pixels covered by opaque geometry (`depth` > 0).
double relativeRmse(const ImageData& img, const ImageData& fwd, const ImageData& depth) {
  double err = 0, ref = 0;
  for (size_t i = 0; i < depth.pixels.size(); ++i) {
    if (!(depth.pixels[i] > 0.0f)) continue;
    for (size_t c = 0; c < 3; ++c) {
      const double a = img.pixels[i * 4 + c], b = fwd.pixels[i * 4 + c];
      err += (a - b) * (a - b);
      ref += b * b;
    }
  }
  return ref > 0 ? std::sqrt(err / ref) : 0.0;
}

int runBench(const BenchArgs& a) {
  Settings base = makeSettings(a.width, a.height, a.preset, a.hdr32, a.lighting);
  if (a.repeats == 0) throw Error("--repeats must be at least 1");
  std::vector<LightingMode> modes;
  for (const std::string& m : a.modes) modes.push_back(parseMode(m));
  if (!a.json.empty()) checkWritable(a.json, "--json");
  auto ctx = makeContext();
  JsonWriter j;
  j.beginObject();
  j.value("device", ctx->deviceName()).value("driver", ctx->driverInfo());
  j.beginArray("runs");
  std::printf("%-10s %-8s %6s %10s  %s\n", "scene", "mode", "lights", "frame_ms",
              "passes (median GPU ms)");
  for (uint32_t lights : a.lights) {
    SceneArgs sa = a.scene;
    sa.lights = lights;
    Scene scene = loadScene(sa);
    Camera camera = pickCamera(scene, sa.camera);
    // The reference for rgb_rmse_vs_forward: one forward frame, masked by opaque depth.
    Frame forwardFrame, depthFrame;
    if (a.reference) {
      Settings fs = base;
      fs.mode = LightingMode::Forward;
      forwardFrame = Renderer(ctx, fs).render(scene, camera);
      Settings ds = base;
      ds.mode = LightingMode::Deferred;
      ds.aovs = AovSet::of({Aov::Depth});
      depthFrame = Renderer(ctx, ds).render(scene, camera);
    }
    for (LightingMode mode : modes) {
      Settings settings = base;
      settings.mode = mode;
      Renderer renderer(ctx, settings);
      renderer.render(scene, camera);  // warm-up: upload, pipeline creation, first touch
      std::vector<double> frameMs;
      std::map<std::string, std::vector<double>> passMs;
      Frame last;
      for (uint32_t r = 0; r < a.repeats; ++r) {
        last = renderer.render(scene, camera);
        frameMs.push_back(last.stats.frameMs);
        for (const PassTiming& t : last.stats.passes) passMs[t.name].push_back(t.ms);
      }
      reportOverflow(last);
      Summary fsum = summarize(frameMs);
      j.beginObject();
      j.value("scene", scene.name).value("width", a.width).value("height", a.height);
      j.value("mode", toString(mode)).value("preset", toString(settings.preset));
      j.value("lights", lights).value("repeats", a.repeats);
      j.beginObject("frame_ms").value("median", fsum.median).value("min", fsum.min);
      j.value("max", fsum.max).endObject();
      j.beginObject("passes");
      std::string table;
      for (const PassTiming& t : last.stats.passes) {
        Summary ps = summarize(passMs[t.name]);
        j.beginObject(t.name).value("median_ms", ps.median).value("min_ms", ps.min);
        j.value("max_ms", ps.max).endObject();
        char buf[96];
        std::snprintf(buf, sizeof buf, "%s %.2f  ", t.name.c_str(), ps.median);
        table += buf;
      }
      j.endObject();
      j.beginObject("counters");
      j.value("bytes_allocated", last.stats.bytesAllocated);
      j.value("scene_bytes", last.stats.sceneBytes);
      j.value("triangles", last.stats.triangles);
      for (const char* key : {"lights_per_tile_mean", "lights_per_tile_max", "tile_overflows"}) {
        auto it = last.stats.counters.find(key);
        j.value(key, it != last.stats.counters.end() ? it->second : 0.0);
      }
      j.endObject();
      if (a.reference) {
        const double rmse = mode == LightingMode::Forward
                                ? 0.0
                                : relativeRmse(last.beauty, forwardFrame.beauty,
                                               *depthFrame.find(Aov::Depth));
        j.beginObject("error").value("rgb_rmse_vs_forward", rmse).endObject();
        char buf[64];
        std::snprintf(buf, sizeof buf, "rgb_rmse_vs_forward %.2e", rmse);
        table += buf;
      }
      j.endObject();
      std::printf("%-10s %-8s %6u %10.2f  %s\n", scene.name.c_str(),
                  std::string(toString(mode)).c_str(), lights, fsum.median, table.c_str());
      std::fflush(stdout);
    }
  }
  j.endArray();
  j.endObject();
  if (!a.json.empty()) writeText(a.json, j.str());
  std::printf("(%ux%u, GPU ms from timestamps, medians of %u repeats after one warm-up frame; "
              "%s)\n",
              a.width, a.height, a.repeats, ctx->deviceName().c_str());
  return validationExitCode(*ctx);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gloam: deferred shading and screen-space effects on Vulkan"};
  app.require_subcommand(0, 1);

  RenderArgs render;
  CLI::App* rc = app.add_subcommand("render", "render one frame to EXR (+ PNG)");
  addSceneOptions(rc, render.scene, true);
  addLightingOptions(rc, render.lighting);
  rc->add_option("--mode", render.mode, "lighting: forward, deferred or tiled");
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
  addLightingOptions(bc, bench.lighting);
  bc->add_option("--modes", bench.modes, "lighting modes, e.g. forward,deferred,tiled")
      ->delimiter(',');
  bc->add_flag("--reference", bench.reference,
               "add each run's error: rgb_rmse_vs_forward (relative to the forward image)");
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
