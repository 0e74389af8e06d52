// gloam: the command-line front end of the library (render, bench).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <map>

#include "bench.h"
#include "camera_path.h"
#include "common.h"
#include "graph_output.h"
#include "options.h"
#include "frame/lights.h"
#include "metrics.h"
#include "reference/ao_reference.h"
#include "reference/reflection_reference.h"
#include "reference/shadow_reference.h"
#include "sweep.h"
#include "temporal_bench.h"

using namespace gloam;
using namespace gloam::cli;

namespace {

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
  std::string view = "beauty";
  std::string graph;          // --graph F.svg|F.dot
  std::string pipelineCache;  // --pipeline-cache F
  bool hdr32 = false;
  // A run of frames (docs/temporal.md): the camera along --path, the animation from --time on.
  uint32_t frames = 1;
  std::string path = "static";
  std::string outPattern;  // --out-pattern out/f%04d.exr: every frame's EXR
  double fps = 30.0;
};

// "out/f%04d.exr" -> the name of frame i. Exactly one %d or %0Nd (N 1..9); %% is a percent.
std::string patternName(const std::string& pattern, uint32_t i) {
  std::string out;
  int conversions = 0;
  for (size_t k = 0; k < pattern.size(); ++k) {
    if (pattern[k] != '%') {
      out += pattern[k];
      continue;
    }
    if (k + 1 < pattern.size() && pattern[k + 1] == '%') {
      out += '%';
      ++k;
      continue;
    }
    size_t e = k + 1;
    int width = 0;
    if (e < pattern.size() && pattern[e] == '0' && e + 1 < pattern.size() &&
        pattern[e + 1] >= '1' && pattern[e + 1] <= '9') {
      width = pattern[e + 1] - '0';
      e += 2;
    }
    if (e >= pattern.size() || pattern[e] != 'd')
      throw Error("--out-pattern '" + pattern + "': only %d, %0Nd (N 1..9) and %% are allowed");
    std::string n = std::to_string(i);
    if (int(n.size()) < width) n = std::string(size_t(width) - n.size(), '0') + n;
    out += n;
    ++conversions;
    k = e;
  }
  if (conversions != 1)
    throw Error("--out-pattern '" + pattern + "' needs exactly one %d or %0Nd (the frame number)");
  return out;
}

// The distance the built-in paths turn about: to the centre of the scene's bounds.
float pathFocus(const Scene& scene, const Camera& camera) {
  const Bounds b = scene.bounds();
  if (b.empty()) return 1.0f;
  return std::max(glm::length(0.5f * (b.min + b.max) - camera.position()), 1e-3f);
}

struct ReferenceArgs {
  SceneArgs scene;
  uint32_t width = 320, height = 180;
  bool ao = false;
  bool shadows = false;
  bool reflections = false;
  uint32_t rays = 256;
  float radius = SsaoSettings{}.radius;
  std::string out = "reference.exr";
  // The camera of the last of `frames` frames along `path` (as `gloam render --frames N
  // --path P --fps F` moves it), so a temporal run's last frame can be compared.
  uint32_t frames = 1;
  std::string path = "static";
  double fps = 30.0;
};

// The ray-traced AO of the surfaces the G-buffer sees, as an EXR layer next to them.
int runReference(const ReferenceArgs& a) {
  if (!a.ao && !a.shadows && !a.reflections)
    throw Error("gloam reference: say which reference (--ao, --shadows, --reflections)");
  checkRange("--rays", a.rays, 1, kMaxRays);
  checkPositive("--ao-radius", a.radius);
  checkRange("--width", a.width, 1, kMaxImageSide);
  checkRange("--height", a.height, 1, kMaxImageSide);
  checkRange("--frames", a.frames, 1, 100000);
  if (!(a.fps > 0.0 && a.fps <= 1e6)) throw Error("--fps must be in (0, 1e6]");
  checkOutputs({{a.out, "--out"}});
  Settings s;
  s.width = a.width;
  s.height = a.height;
  s.mode = LightingMode::Deferred;
  s.ssao.enabled = false;
  s.aovs = AovSet::of({Aov::Depth, Aov::Normal, Aov::Roughness});
  // --shadows: the lights a shadowed frame (default shadow settings) gives maps to.
  s.shadows.enabled = a.shadows;
  validate(s, ~0u);
  Scene scene = loadScene(a.scene);
  Camera camera = pickCamera(scene, a.scene.camera);
  if (a.frames > 1 || a.path != "static") {
    const double last = double(a.frames - 1) / a.fps;
    camera = makePath(a.path, camera, pathFocus(scene, camera), last).at(last, camera);
  }
  auto ctx = makeContext();
  Frame f = Renderer(ctx, s).render(scene, camera);
  std::vector<const ImageData*> layers{f.find(Aov::Depth), f.find(Aov::Normal)};
  ImageData ao, shadow;
  if (a.ao) {
    ao = reference::AoReference(scene).aoImage(camera, *f.find(Aov::Depth), *f.find(Aov::Normal),
                                               a.radius, a.rays);
    layers.insert(layers.begin(), &ao);
    std::printf("gloam reference: ray-traced AO (%u rays, radius %g) of %s %ux%u -> %s\n", a.rays,
                a.radius, scene.name.c_str(), a.width, a.height, a.out.c_str());
  }
  if (a.shadows) {
    PackedLights packed = packLights(scene.lights, s.lightCutoff);
    reference::markShadowedLights(packed, scene.lights, f.stats.shadowedLights);
    shadow = reference::ShadowTracer(scene)
                 .image(camera, *f.find(Aov::Depth), *f.find(Aov::Normal), packed)
                 .visibility;
    layers.push_back(&shadow);
    std::printf(
        "gloam reference: ray-traced visibility of %zu shadowed lights of %s %ux%u -> "
        "%s\n",
        f.stats.shadowedLights.size(), scene.name.c_str(), a.width, a.height, a.out.c_str());
  }
  ImageData reflection;
  if (a.reflections) {
    // Mirror rays of the surfaces below the roughness cutoff, hits lit like a frame without
    // shadows, misses shaded with the frame's ambient (docs/ssr.md).
    reflection = reference::ReflectionTracer(scene)
                     .trace(camera, *f.find(Aov::Depth), *f.find(Aov::Normal),
                            *f.find(Aov::Roughness), s.ssr.roughnessCutoff,
                            packLights(scene.lights, s.lightCutoff), referenceAmbient(s))
                     .color;
    layers.push_back(&reflection);
    std::printf("gloam reference: ray-traced mirror reflections of %s %ux%u -> %s\n",
                scene.name.c_str(), a.width, a.height, a.out.c_str());
  }
  writeExr(a.out, layers);
  return validationExitCode(*ctx);
}

int runRender(const RenderArgs& a) {
  if (a.lighting.culling.size() > 1) throw Error("render takes one --culling mode");
  if (a.lighting.guardBands.size() > 1) throw Error("render takes one --guard-band");
  Settings settings = makeSettings(a.width, a.height, a.preset, a.hdr32, a.lighting);
  settings.mode = parseMode(a.mode);
  settings.aovs = parseAovList(a.aov);
  settings.view = parseViewName(a.view);
  // Every output is checked before the frame, and no two may be one file: a bad --stats once
  // failed only after the EXR and PNG were written, and --png equal to --out overwrote it.
  std::vector<std::pair<std::string, const char*>> outputs{{a.out, "--out"}};
  if (!a.png.empty()) outputs.push_back({a.png, "--png"});
  if (!a.stats.empty()) outputs.push_back({a.stats, "--stats"});
  if (!a.graph.empty()) outputs.push_back({a.graph, "--graph"});
  if (!a.pipelineCache.empty()) outputs.push_back({a.pipelineCache, "--pipeline-cache"});
  checkRange("--frames", a.frames, 1, 100000);
  if (!(a.fps > 0.0 && a.fps <= 1e6)) throw Error("--fps must be in (0, 1e6]");
  if (!a.outPattern.empty()) {
    patternName(a.outPattern, 0);  // checks the pattern
    for (uint32_t i : {0u, a.frames - 1})
      checkWritable(patternName(a.outPattern, i), "--out-pattern");
  }
  checkOutputs(outputs);
  Scene scene = loadScene(a.scene);
  const Camera start = pickCamera(scene, a.scene.camera);
  const CameraPath path =
      makePath(a.path, start, pathFocus(scene, start), double(a.frames - 1) / a.fps);
  scaleToScene(settings, scene, a.lighting);
  double t0 = 0.0;
  if (!a.scene.time.empty()) t0 = std::strtod(a.scene.time.c_str(), nullptr);  // checked

  auto ctx = makeContext();
  // Plan before building anything, so a bad request fails fast.
  planFrame(scene.features(), settings, ctx->limits());
  if (!a.pipelineCache.empty()) loadCache(*ctx, a.pipelineCache);
  Renderer renderer(ctx, settings);
  Frame frame;
  Camera camera = start;
  for (uint32_t i = 0; i < a.frames; ++i) {
    const double t = double(i) / a.fps;
    camera = path.at(t, start);
    if (!a.scene.time.empty() && i > 0) scene.animate(float(t0 + t), a.scene.animation);
    frame = renderer.render(scene, camera);
    if (!a.outPattern.empty()) writeExr(patternName(a.outPattern, i), frame, settings.aovs);
  }
  reportOverflow(frame);
  writeExr(a.out, frame, settings.aovs);
  if (!a.png.empty()) writePng(a.png, frame.width, frame.height, frame.ldrRgba8);
  if (!a.stats.empty()) writeText(a.stats, statsJson(*ctx, settings, a.preset, frame));
  if (!a.graph.empty()) writeFrameGraph(renderer, a.graph);
  if (!a.pipelineCache.empty()) saveCache(*ctx, a.pipelineCache);
  if (a.frames > 1)
    std::printf("gloam render: %u frames along '%s'; the last:\n", a.frames, path.name.c_str());
  std::printf("gloam render: %s %ux%u on %s: %.2f ms GPU (", scene.name.c_str(), frame.width,
              frame.height, ctx->deviceName().c_str(), frame.stats.frameMs);
  for (size_t i = 0; i < frame.stats.passes.size(); ++i)
    std::printf("%s%s %.2f", i ? ", " : "", frame.stats.passes[i].name.c_str(),
                frame.stats.passes[i].ms);
  std::printf(") -> %s%s%s\n", a.out.c_str(), a.png.empty() ? "" : " + ", a.png.c_str());
  for (const std::string& n : frame.stats.notes) std::printf("  note: %s\n", n.c_str());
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
  rc->add_option("--mode", render.mode, "lighting: forward, deferred, tiled or volumes");
  rc->add_option("--width", render.width, "image width");
  rc->add_option("--height", render.height, "image height");
  rc->add_option("--preset", render.preset, "fast|balanced|quality|reference");
  rc->add_option("--out", render.out, "EXR output (beauty + AOV layers)");
  rc->add_option("--png", render.png, "PNG output of the tonemapped beauty ('' for none)");
  rc->add_option("--aov", render.aov, "AOV list, e.g. albedo,normal,depth, or all");
  rc->add_option("--stats", render.stats, "write passes planned and run, ms, bytes as JSON");
  rc->add_flag("--hdr32", render.hdr32, "RGBA32F HDR target (accuracy setting)");
  rc->add_option("--view", render.view,
                 "what the PNG shows: beauty, or a debug view of one AOV (docs/viewer.md)");
  rc->add_option("--graph", render.graph,
                 "draw the compiled frame graph: F.svg (Graphviz) or F.dot (docs/architecture.md)");
  rc->add_option(
      "--pipeline-cache", render.pipelineCache,
      "load the Vulkan pipeline cache from F if it exists, save it there after the frame");
  rc->add_option("--frames", render.frames,
                 "render N frames along --path (temporal reuse accumulates over them); --out and "
                 "--png get the last");
  rc->add_option("--path", render.path,
                 "camera path: static, orbit, dolly, strafe, or FILE.json (docs/temporal.md)");
  rc->add_option("--out-pattern", render.outPattern,
                 "write every frame's EXR, e.g. out/f%04d.exr (the folder must exist)");
  rc->add_option("--fps", render.fps, "frames per second of the path and the animation (30)");

  BenchArgs bench;
  CLI::App* bc = app.add_subcommand("bench", "GPU timings per pass (medians over repeats)");
  addSceneOptions(bc, bench.scene, false);
  addLightingOptions(bc, bench.lighting, false);
  TemporalBenchArgs temporalBench;
  CLI::Option* to = bc->add_flag(
      "--temporal", temporalBench.enabled,
      "per frame along --path, each preset with and without temporal reuse against the "
      "ray-traced references of each frame (docs/temporal.md)");
  bc->add_option("--path", temporalBench.path,
                 "with --temporal: static, orbit, dolly, strafe or FILE.json")
      ->needs(to);
  bc->add_option("--frames", temporalBench.frames, "with --temporal: frames along the path (2..1000)")
      ->needs(to);
  bc->add_option("--glossy-samples", temporalBench.glossySamples,
                 "with --temporal: GGX samples per pixel of the glossy SSR reference (0: none; "
                 "docs/temporal.md)")
      ->needs(to);
  bc->add_option("--modes", bench.modes, "lighting modes, e.g. forward,deferred,tiled")
      ->delimiter(',');
  bc->add_option("--presets", bench.presets, "presets, e.g. fast,balanced,quality,reference")
      ->delimiter(',');
  bc->add_option("--ssr", bench.ssr, "reflection modes: hiz, linear")->delimiter(',');
  bc->add_flag("--reference", bench.reference,
               "add each run's errors: rgb_rmse_vs_forward, and ao_mae/ao_rmse (with halo and "
               "border bands) against ray-traced AO");
  bc->add_option("--reference-rays", bench.referenceRays, "rays per pixel of the AO reference");

  ReferenceArgs ref;
  CLI::App* fc = app.add_subcommand(
      "reference", "CPU references (ray-traced AO, shadow visibility and mirror reflections with Embree)");
  addSceneOptions(fc, ref.scene, true);
  fc->add_option("--width", ref.width, "image width");
  fc->add_option("--height", ref.height, "image height");
  fc->add_flag("--ao", ref.ao, "ray-traced ambient occlusion (layer ao_reference.Y)");
  fc->add_flag("--shadows", ref.shadows,
               "ray-traced visibility of the lights a --shadows frame shadows, weighted like "
               "the shadow AOV (layer shadow_reference.Y, docs/shadows.md)");
  fc->add_flag("--reflections", ref.reflections,
               "ray-traced mirror reflections of the surfaces below the SSR roughness cutoff, "
               "misses shaded with the ambient sky (layer reflection_reference.RGB, docs/ssr.md)");
  fc->add_option("--rays", ref.rays, "cosine-weighted rays per pixel");
  fc->add_option("--ao-radius", ref.radius, "AO radius in world units");
  fc->add_option("--out", ref.out,
                 "EXR with layers depth.Z, normal.XYZ and ao_reference.Y / shadow_reference.Y");
  fc->add_option("--frames", ref.frames,
                 "trace from the camera of the last of N frames along --path (as gloam render)");
  fc->add_option("--path", ref.path, "static|orbit|dolly|strafe|FILE.json (with --frames)");
  fc->add_option("--fps", ref.fps, "frames per second of the path (30)");
  bc->add_option("--width", bench.width, "image width");
  bc->add_option("--height", bench.height, "image height");
  bc->add_option("--preset", bench.preset, "fast|balanced|quality|reference");
  bc->add_option("--lights", bench.lights, "light counts, e.g. 1,16,256")->delimiter(',');
  bc->add_option("--repeats", bench.repeats, "timed frames per run");
  bc->add_option("--json", bench.json, "write results in the bench JSON schema");
  bc->add_flag("--hdr32", bench.hdr32, "RGBA32F HDR target");
  CLI::Option* floorOpt = bc->add_flag(
      "--floor", bench.floor,
      "also time each pass's floor kernel (same image traffic and sample/light counts), with "
      "floor_ms and ratio per pass (docs/benchmarks.md)");
  floorOpt->excludes(to);
  SweepArgs sweep;
  CLI::Option* so = bc->add_option(
      "--sweep", sweep.file,
      "run the knob sweep described in FILE.json (docs/tradeoffs.md) instead of the lists");
  bc->add_option("--csv", sweep.csv, "with --sweep: the CSV (default: the --json path, .csv)")
      ->needs(so);
  bc->add_option("--images", sweep.images,
                 "with --sweep: write the presets' AO/reflection EXRs and the references here")
      ->needs(so);
  bc->add_option("--front-check", sweep.frontCheck,
                 "with --sweep: COST,ERROR (e.g. 0.1,0.02): exit 4 when another setting is more "
                 "than COST cheaper and ERROR more accurate than a preset")
      ->needs(so);
  for (const char* other : {"--modes", "--presets", "--ssr", "--lights", "--preset", "--width",
                            "--height", "--repeats", "--reference", "--scene", "--demo", "--floor"})
    so->excludes(bc->get_option(other));
  // A glTF scene brings its own lights: a --lights list with it would be ignored silently.
  bc->get_option("--lights")->excludes(bc->get_option("--scene"));

  // A file-size limit (RLIMIT_FSIZE) then fails the write with EFBIG, which leaves the previous
  // output in place and removes the temporary file, instead of killing the process midway.
  std::signal(SIGXFSZ, SIG_IGN);

  CLI11_PARSE(app, argc, argv);
  try {
    if (*bc && !sweep.file.empty()) {
      sweep.json = bench.json;
      return runSweep(sweep);
    }
    if (*bc && temporalBench.enabled) return runTemporalBench(bench, temporalBench);
    if (*bc) return runBench(bench);
    if (*fc) return runReference(ref);
    return runRender(render);  // no subcommand: render the demo scene with defaults
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gloam: error: %s\n", e.what());
    return 2;
  }
}
