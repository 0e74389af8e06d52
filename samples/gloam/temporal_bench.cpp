// gloam bench --temporal (docs/temporal.md): per frame along a camera path, each preset with
// and without temporal reuse against the ray-traced AO and reflections of that frame's camera.
#include "temporal_bench.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

#include "camera_path.h"
#include "frame/lights.h"
#include "json.h"
#include "metrics.h"
#include "reference/ao_metrics.h"
#include "reference/ao_reference.h"
#include "reference/reflection_reference.h"

namespace gloam::cli {

namespace {

constexpr uint32_t kDisocclusionBins = 9;  // k = 0..8 frames since a pixel became visible

// What the references need of one frame: its camera, depth, normals, roughness, the AO and
// mirror reflections traced from them, and per pixel the frames since its surface became
// visible (ground truth, from depth and cameras alone).
struct FrameTruth {
  Camera camera;
  Frame geometry;  // depth, normal, roughness
  ImageData ao;
  reference::ReflectionReference reflection;
  ImageData glossy;  // the glossy reflection reference (--glossy-samples), or empty
  std::vector<uint32_t> visibleFor;  // frames; 0: newly visible (disoccluded) in this frame
};

// The world point at view distance t behind pixel (x, y), for either projection: the pixel's
// ray through two unprojected depths, cut at view z = -t.
glm::vec3 worldAt(const Camera& c, float t, uint32_t x, uint32_t y, uint32_t w, uint32_t h) {
  const glm::mat4 inv = glm::inverse(c.projection(float(w) / float(h)));
  const glm::vec2 ndc((x + 0.5f) / w * 2.0f - 1.0f, (y + 0.5f) / h * 2.0f - 1.0f);
  glm::vec4 a = inv * glm::vec4(ndc, 1.0f, 1.0f), b = inv * glm::vec4(ndc, 0.5f, 1.0f);
  const glm::vec3 pa = glm::vec3(a) / a.w, pb = glm::vec3(b) / b.w;
  const glm::vec3 dir = pb - pa;
  const float s = std::abs(dir.z) > 0.0f ? (-t - pa.z) / dir.z : 0.0f;
  return glm::vec3(c.world * glm::vec4(pa + s * dir, 1.0f));
}

// Frames since each pixel's surface became visible: a pixel whose point, seen from the
// previous camera, is hidden there (the depth there is more than 2 % nearer or farther) or off
// screen is newly visible (0); otherwise one more than its previous pixel's count.
void trackVisibility(FrameTruth& cur, const FrameTruth* prev, uint32_t w, uint32_t h) {
  const ImageData& d = *cur.geometry.find(Aov::Depth);
  cur.visibleFor.assign(size_t(w) * h, 0);
  if (!prev) return;
  const ImageData& pd = *prev->geometry.find(Aov::Depth);
  const glm::mat4 pvp = prev->camera.projection(float(w) / float(h)) * prev->camera.view();
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      const float t = d.at(x, y, 0);
      if (!(t > 0.0f)) continue;
      const glm::vec3 p = worldAt(cur.camera, t, x, y, w, h);
      const glm::vec4 clip = pvp * glm::vec4(p, 1.0f);
      if (!(clip.w > 0.0f)) continue;
      const glm::vec2 uv = glm::vec2(clip) / clip.w * 0.5f + 0.5f;
      const int qx = int(std::floor(uv.x * w)), qy = int(std::floor(uv.y * h));
      if (qx < 0 || qy < 0 || qx >= int(w) || qy >= int(h)) continue;
      const float expected = -(prev->camera.view() * glm::vec4(p, 1.0f)).z;
      const float there = pd.at(uint32_t(qx), uint32_t(qy), 0);
      if (!(std::abs(there - expected) <= 0.02f * expected)) continue;
      cur.visibleFor[size_t(y) * w + x] = prev->visibleFor[size_t(qy) * w + uint32_t(qx)] + 1;
    }
}

struct Run {
  std::string preset, variant;
  bool temporal = false;
  std::vector<double> aoMae, aoRmse, frameMs, aoMs, ssrMs;
  // Parts of aoMs: the SSAO pass, the AO resolve, the history's copies of depth and normals.
  std::vector<double> ssaoMs, resolveMs, historyMs;
  std::vector<double> recall, precision, colorRmse, glossyRmse;
  // Per k = 0..8: AO error over pixels that became visible k frames ago (all frames).
  std::vector<double> disSum = std::vector<double>(kDisocclusionBins, 0.0);
  std::vector<double> disCount = std::vector<double>(kDisocclusionBins, 0.0);
  double ghostPixels = 0, ghostErr = 0, coveredPixels = 0;
  double shimmer = 0, shimmerRef = 0;
};

double mean(const std::vector<double>& v, size_t from) {
  double s = 0;
  size_t n = 0;
  for (size_t i = from; i < v.size(); ++i) s += v[i], ++n;
  return n ? s / double(n) : 0.0;
}

double passMs(const Frame& f, std::initializer_list<const char*> names) {
  double ms = 0;
  for (const PassTiming& t : f.stats.passes)
    for (const char* n : names)
      if (t.name == n) ms += t.ms;
  return ms;
}

}  // namespace

int runTemporalBench(const BenchArgs& a, const TemporalBenchArgs& t) {
  Settings unscaled = makeSettings(a.width, a.height, a.preset, a.hdr32, a.lighting);
  checkRange("--reference-rays", a.referenceRays, 1, kMaxRays);
  checkRange("--frames", t.frames, 2, 1000);
  checkRange("--glossy-samples", t.glossySamples, 0, 65536);
  std::vector<Preset> presets;
  for (const std::string& p :
       a.presets.empty() ? std::vector<std::string>{"fast", "balanced", "quality"} : a.presets) {
    auto parsed = parsePreset(p);
    if (!parsed)
      throw Error("unknown preset '" + p + "' (known: fast, balanced, quality, reference)");
    presets.push_back(*parsed);
  }
  if (!a.json.empty()) checkOutputs({{a.json, "--json"}});
  Scene scene = loadScene(a.scene);
  Settings base = unscaled;
  scaleToScene(base, scene, a.lighting);
  const uint32_t w = base.width, h = base.height;
  const Camera start = pickCamera(scene, a.scene.camera);
  const Bounds b = scene.bounds();
  const float focus =
      b.empty() ? 1.0f : std::max(glm::length(0.5f * (b.min + b.max) - start.position()), 1e-3f);
  const double fps = 30.0;
  const CameraPath path = makePath(t.path, start, focus, double(t.frames - 1) / fps);
  const bool staticPath = t.path == "static";
  auto ctx = makeContext();

  // The references of every frame (shared by all runs: the same cameras).
  std::printf("gloam bench --temporal: %s %ux%u, %u frames along '%s', references with %u rays\n",
              scene.name.c_str(), w, h, t.frames, t.path.c_str(), a.referenceRays);
  std::vector<FrameTruth> truth(t.frames);
  {
    Settings ds = base;
    ds.mode = LightingMode::Deferred;
    ds.ssao.enabled = false;
    ds.ssr.enabled = false;
    ds.aovs = AovSet::of({Aov::Depth, Aov::Normal, Aov::Roughness});
    Renderer r(ctx, ds);
    const reference::AoReference aoRef(scene);
    const reference::ReflectionTracer tracer(scene);
    const PackedLights lights = packLights(scene.lights, base.lightCutoff);
    for (uint32_t i = 0; i < t.frames; ++i) {
      FrameTruth& ft = truth[i];
      ft.camera = path.at(double(i) / fps, start);
      if (staticPath && i > 0) {
        ft = truth[0];
        trackVisibility(ft, &truth[i - 1], w, h);
        continue;
      }
      ft.geometry = r.render(scene, ft.camera);
      ft.ao = aoRef.aoImage(ft.camera, *ft.geometry.find(Aov::Depth), *ft.geometry.find(Aov::Normal),
                            base.ssao.radius, a.referenceRays);
      if (base.ssr.enabled)
        ft.reflection = tracer.trace(ft.camera, *ft.geometry.find(Aov::Depth),
                                     *ft.geometry.find(Aov::Normal),
                                     *ft.geometry.find(Aov::Roughness), base.ssr.roughnessCutoff,
                                     lights, {});
      if (base.ssr.enabled && t.glossySamples > 0)
        ft.glossy = tracer.traceGlossy(ft.camera, *ft.geometry.find(Aov::Depth),
                                       *ft.geometry.find(Aov::Normal),
                                       *ft.geometry.find(Aov::Roughness), base.ssr.roughnessCutoff,
                                       lights, referenceAmbient(base), t.glossySamples);
      trackVisibility(ft, i ? &truth[i - 1] : nullptr, w, h);
    }
  }

  const auto late = [](const std::vector<double>& v) {  // the median of frames 9+
    return v.size() > 8 ? summarize({v.begin() + 8, v.end()}).median : 0.0;
  };
  // Per preset: single frames, and temporal reuse; on a static camera also "jittered" (the
  // per-frame sequence without accumulation, maxHistory 1): the shimmer accumulation removes.
  // Every run's renderer exists at once and the runs take turns frame by frame, so each run's
  // frame k is timed within the same second as the others': the cost ratios (fast with
  // temporal reuse over quality single) compare frames measured side by side, not runs
  // minutes apart on a host whose load drifts.
  struct Job {
    Settings s;
    Run run;
    std::unique_ptr<Renderer> r;
    std::vector<ImageData> aoFrames;
  };
  std::vector<Job> jobs;
  for (Preset preset : presets)
    for (int variant = 0; variant < (staticPath ? 3 : 2); ++variant) {
      const bool temporal = variant > 0;
      Settings s = base;
      applyPreset(s, preset);
      // Explicit SSAO knobs win over the preset's (to measure a candidate preset).
      if (a.lighting.ssaoRays) s.ssao.rays = *a.lighting.ssaoRays;
      if (a.lighting.ssaoSteps) s.ssao.steps = *a.lighting.ssaoSteps;
      if (a.lighting.noSsaoBlur) s.ssao.blur = false;
      s.temporal.ao = s.temporal.ssr = temporal;
      s.temporal.aoBeforeBlur = !a.lighting.aoAfterBlur;
      s.temporal.shrinkAge = a.lighting.shrinkAge;
      s.temporal.blurTiles = !a.lighting.noAoBlurTiles;
      s.temporal.fusedResolve = !a.lighting.noFusedResolve;
      s.temporal.maxHistory = variant == 2 ? 1u : a.lighting.history;
      s.ssr.readHits = s.ssr.enabled;
      s.aovs = AovSet::of({Aov::Ao, Aov::Reflection, Aov::History});
      s.aovs.bits |= AovSet::kAllAvailable;
      Job job;
      job.s = s;
      job.run.preset = std::string(toString(preset));
      job.run.temporal = temporal;
      job.run.variant = variant == 0 ? "single" : variant == 1 ? "temporal" : "jittered";
      job.r = std::make_unique<Renderer>(ctx, s);
      jobs.push_back(std::move(job));
    }
  for (uint32_t i = 0; i < t.frames; ++i)
    for (Job& job : jobs) {
      const Settings& s = job.s;
      Run& run = job.run;
      const bool temporal = run.temporal;
      const FrameTruth& ft = truth[i];
      const Frame f = job.r->render(scene, ft.camera);
      const ImageData& depth = *ft.geometry.find(Aov::Depth);
      if (const ImageData* ao = f.find(Aov::Ao)) {
        const reference::AoError e = reference::aoError(*ao, ft.ao, depth);
        run.aoMae.push_back(e.mae);
        run.aoRmse.push_back(e.rmse);
        const ImageData* hist = f.find(Aov::History);
        for (size_t p = 0; p < size_t(w) * h; ++p) {
          if (!(depth.pixels[p] > 0.0f)) continue;
          const double err = std::abs(double(ao->pixels[p]) - ft.ao.pixels[p]);
          const uint32_t k = ft.visibleFor[p];
          if (i > 0 && k < kDisocclusionBins) run.disSum[k] += err, run.disCount[k] += 1;
          // Ghosting: history was kept (age > 1) where the truth says the surface is new.
          if (temporal && hist && i > 0) {
            run.coveredPixels += 1;
            if (k == 0 && hist->pixels[p * 2] > 1.5f) run.ghostPixels += 1, run.ghostErr += err;
          }
        }
        if (staticPath) job.aoFrames.push_back(*ao);
      }
      if (s.ssr.enabled && !ft.reflection.cls.empty() && !f.reflectionHits.pixels.empty()) {
        const SsrError e = ssrError(f, ft.reflection, *ft.geometry.find(Aov::Roughness));
        run.recall.push_back(e.recall);
        run.precision.push_back(e.precision);
        run.colorRmse.push_back(e.colorRmse);
      }
      if (!ft.glossy.pixels.empty())
        if (const ImageData* refl = f.find(Aov::Reflection))
          run.glossyRmse.push_back(glossyRmse(*refl, ft.glossy, *ft.geometry.find(Aov::Roughness),
                                              base.ssr.roughnessCutoff));
      run.frameMs.push_back(f.stats.frameMs);
      // Temporal AO's cost includes the history's copies of depth and normals ("history"),
      // which exist only for temporal reuse: all of it, though temporal SSR (on here too)
      // reads them. With the resolve fused into the SSAO pass, "ssao" holds it.
      run.aoMs.push_back(passMs(f, {"ssao", "ssao_blur", "ao_temporal", "history"}));
      run.ssaoMs.push_back(passMs(f, {"ssao"}));
      run.resolveMs.push_back(passMs(f, {"ao_temporal"}));
      run.historyMs.push_back(passMs(f, {"history"}));
      run.ssrMs.push_back(passMs(f, {"reflections", "ssr_temporal", "composite"}));
    }
  std::vector<Run> runs;
  for (Job& job : jobs) {
    job.r.reset();
    Run& run = job.run;
    const std::vector<ImageData>& aoFrames = job.aoFrames;
    // Shimmer: per-pixel standard deviation of the AO over the second half of a static run.
    if (staticPath && aoFrames.size() >= 4) {
      const size_t from = aoFrames.size() / 2, n = aoFrames.size() - from;
      const ImageData& depth = *truth[0].geometry.find(Aov::Depth);
      double sum = 0;
      size_t px = 0;
      for (size_t p = 0; p < size_t(w) * h; ++p) {
        if (!(depth.pixels[p] > 0.0f)) continue;
        double m = 0, m2 = 0;
        for (size_t k = from; k < aoFrames.size(); ++k) {
          const double v = aoFrames[k].pixels[p];
          m += v, m2 += v * v;
        }
        m /= double(n);
        sum += std::sqrt(std::max(0.0, m2 / double(n) - m * m));
        ++px;
      }
      run.shimmer = px ? sum / double(px) : 0.0;
    }
    runs.push_back(std::move(run));
    const Run& q = runs.back();
    const size_t half = q.aoMae.size() / 2;
    std::printf(
        "%-9s %-8s ao_mae first %.4f after 8 %.4f steady %.4f  ssr recall %.3f precision %.3f "
        "colour %.3f glossy %.3f  ms: frame %.1f ao %.1f (frames 9+: median %.1f, ssao %.1f, "
        "resolve %.1f, history %.1f) ssr %.1f  "
        "shimmer %.4f  ghost %.2f%%\n",
        q.preset.c_str(), q.variant.c_str(), q.aoMae.empty() ? 0 : q.aoMae[0],
        q.aoMae.size() > 7 ? q.aoMae[7] : 0.0, mean(q.aoMae, half), mean(q.recall, half),
        mean(q.precision, half), mean(q.colorRmse, half), mean(q.glossyRmse, half),
        mean(q.frameMs, 1), mean(q.aoMs, 1), late(q.aoMs), late(q.ssaoMs), late(q.resolveMs),
        late(q.historyMs), mean(q.ssrMs, 1), q.shimmer,
        q.coveredPixels > 0 ? 100.0 * q.ghostPixels / q.coveredPixels : 0.0);
  }
  std::fflush(stdout);

  // Each run's AO cost against quality's single frames of this run (the target of
  // docs/temporal.md: fast with temporal reuse at <= 0.6x): the ratio of the medians of frames
  // 9+, and the median of the frame-by-frame ratios (frame k of each, timed side by side).
  for (const Run& qs : runs)
    if (qs.preset == "quality" && qs.variant == "single" && late(qs.aoMs) > 0.0)
      for (const Run& q : runs)
        if (q.variant == "temporal") {
          std::vector<double> paired;
          for (size_t k = 8; k < std::min(q.aoMs.size(), qs.aoMs.size()); ++k)
            if (qs.aoMs[k] > 0.0) paired.push_back(q.aoMs[k] / qs.aoMs[k]);
          std::printf("%s temporal: AO ms %.3fx quality single's (frames 9+; frame by frame "
                      "%.3fx)\n",
                      q.preset.c_str(), late(q.aoMs) / late(qs.aoMs),
                      paired.empty() ? 0.0 : summarize(paired).median);
        }

  JsonWriter j;
  j.beginObject();
  j.value("device", ctx->deviceName()).value("driver", ctx->driverInfo());
  j.value("scene", scene.name).value("width", w).value("height", h);
  j.value("path", t.path).value("frames", t.frames).value("reference_rays", a.referenceRays);
  j.value("glossy_samples", t.glossySamples);
  j.beginArray("runs");
  for (const Run& q : runs) {
    j.beginObject();
    j.value("preset", q.preset).value("variant", q.variant);
    auto series = [&](const char* name, const std::vector<double>& v) {
      j.beginArray(name);
      for (double x : v) j.value("", x);
      j.endArray();
    };
    series("ao_mae", q.aoMae);
    series("ao_rmse", q.aoRmse);
    series("ssr_recall", q.recall);
    series("ssr_precision", q.precision);
    series("ssr_color_rmse", q.colorRmse);
    series("ssr_glossy_rmse", q.glossyRmse);
    series("frame_ms", q.frameMs);
    series("ao_ms", q.aoMs);
    series("ssao_ms", q.ssaoMs);
    series("ao_resolve_ms", q.resolveMs);
    series("history_ms", q.historyMs);
    series("ssr_ms", q.ssrMs);
    j.beginArray("ao_mae_by_frames_visible");
    for (uint32_t k = 0; k < kDisocclusionBins; ++k)
      j.value("", q.disCount[k] > 0 ? q.disSum[k] / q.disCount[k] : -1.0);
    j.endArray();
    j.value("shimmer", q.shimmer);
    j.value("ghost_share", q.coveredPixels > 0 ? q.ghostPixels / q.coveredPixels : 0.0);
    j.value("ghost_ao_mae", q.ghostPixels > 0 ? q.ghostErr / q.ghostPixels : 0.0);
    j.endObject();
  }
  j.endArray();
  j.endObject();
  if (!a.json.empty()) writeText(a.json, j.str());
  std::printf("(GPU ms from timestamps, means over frames 2..%u; %s)\n", t.frames,
              ctx->deviceName().c_str());
  return validationExitCode(*ctx);
}

}  // namespace gloam::cli
