// gloam bench: GPU timings per pass (medians over repeats), errors against references.
#include "bench.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

#include "floor_report.h"
#include "frame/lights.h"
#include "json.h"
#include "metrics.h"
#include "refraction_report.h"
#include "reference/ao_metrics.h"
#include "reference/ao_reference.h"
#include "reference/culling_metrics.h"
#include "reference/reflection_reference.h"
#include "reference/shadow_metrics.h"
#include "reference/shadow_reference.h"
#include "scene/texture_mips.h"

namespace gloam::cli {

namespace {

// Texture minification against the minification reference (gloam/minification.hpp): direct
// light only (no ambient, SSAO or SSR; RGBA32F), mip 0 only at kK x the size box-filtered
// down, against the scene rendered with specular anti-aliasing off and on; and each MASK
// material's base colour alpha coverage over mip levels 0..6 with plain and
// coverage-preserving mips (the largest drift from level 0), with the CPU time the chains
// took to build (the GPU-blit chain they replace costs no host time).
struct MinificationReport {
  // Against the reference, per specular AA mode (SpecularAa's order: off, toksvig,
  // geometric, toksvig+geometric).
  std::array<MinificationError, 4> modes;
  struct Mask {
    std::string material;
    double level0 = 0.0, driftPlain = 0.0, driftKept = 0.0, buildMs = 0.0;
  };
  std::vector<Mask> masks;
  double normalBuildMs = 0.0;  // all normal maps' chains with mean lengths
};
constexpr std::array<SpecularAa, 4> kSpecularAaModes{
    SpecularAa::Off, SpecularAa::Toksvig, SpecularAa::Geometric, SpecularAa::ToksvigGeometric};

MinificationReport minificationReport(const std::shared_ptr<Context>& ctx, const Scene& scene,
                                      const Camera& camera, const Settings& base) {
  // 4 x 4 shifts of the 4 x image: 256 samples per pixel. At 640x360 a plain 4 x 4 grid
  // (16 samples) still moved DamagedHelmet's reference energy by 19 % between 4 x and 8 x;
  // 256 and 1024 samples agree within 0.3 % on NormalTangentTest and LightsPunctualLamp and
  // 3 % on DamagedHelmet (docs/gltf.md).
  constexpr uint32_t kK = 4, kJ = 4;
  Settings s = base;
  s.ssao.enabled = false;
  s.ssr.enabled = false;
  s.hdr32 = true;
  s.aovs = AovSet::of({Aov::Beauty});
  for (int c = 0; c < 3; ++c) s.ambientSky[c] = s.ambientGround[c] = 0.0f;
  MinificationReport r;
  const ImageData reference = renderMinificationReference(ctx, scene, camera, s, kK, kJ);
  for (size_t i = 0; i < kSpecularAaModes.size(); ++i) {
    s.textures.specularAa = kSpecularAaModes[i];
    const ImageData img = Renderer(ctx, s).render(scene, camera).beauty;
    r.modes[i] = compareToReference(img, reference);
  }
  using Clock = std::chrono::steady_clock;
  const auto ms = [](Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  };
  std::vector<bool> normalSeen(scene.textures.size(), false);
  for (const Material& m : scene.materials) {
    if (m.normalTexture >= 0 && !normalSeen[size_t(m.normalTexture)]) {
      normalSeen[size_t(m.normalTexture)] = true;
      const auto t0 = Clock::now();
      buildMips(scene.textures[size_t(m.normalTexture)], {-1.0f, true});
      r.normalBuildMs += ms(t0);
    }
    if (m.alphaMode != AlphaMode::Mask || m.baseColorTexture < 0 || m.baseColorFactor.a <= 0.0f)
      continue;
    const Texture& t = scene.textures[size_t(m.baseColorTexture)];
    const float cutoff = std::min(m.alphaCutoff / m.baseColorFactor.a, 1.0f);
    MinificationReport::Mask k;
    k.material = m.name;
    const std::vector<MipLevel> plain = buildMips(t, {});
    const auto t0 = Clock::now();
    const std::vector<MipLevel> kept = buildMips(t, {cutoff, false});
    k.buildMs = ms(t0);
    k.level0 = alphaCoverage(kept[0], cutoff);
    for (size_t l = 1; l < std::min<size_t>(kept.size(), 7); ++l) {
      k.driftPlain = std::max(k.driftPlain, std::abs(alphaCoverage(plain[l], cutoff) - k.level0));
      k.driftKept = std::max(k.driftKept, std::abs(alphaCoverage(kept[l], cutoff) - k.level0));
    }
    r.masks.push_back(k);
  }
  return r;
}

void writeMinification(JsonWriter& j, const MinificationReport& r) {
  j.beginObject("minification");
  for (size_t i = 0; i < kSpecularAaModes.size(); ++i) {
    const std::string mode(toString(kSpecularAaModes[i]));
    j.value("energy_ratio_specular_aa_" + mode, r.modes[i].energyRatio);
    j.value("relative_rmse_specular_aa_" + mode, r.modes[i].relativeRmse);
  }
  j.value("normal_mip_build_ms", r.normalBuildMs);
  j.beginArray("alpha_coverage");
  for (const MinificationReport::Mask& m : r.masks) {
    j.beginObject().value("material", m.material).value("level0", m.level0);
    j.value("max_drift_plain", m.driftPlain).value("max_drift_preserving", m.driftKept);
    j.value("build_ms", m.buildMs).endObject();
  }
  j.endArray();
  j.endObject();
}

}  // namespace

int runBench(const BenchArgs& a) {
  const Settings unscaled = makeSettings(a.width, a.height, a.preset, a.hdr32, a.lighting);
  checkRange("--repeats", a.repeats, 1, kMaxRepeats);
  checkRange("--reference-rays", a.referenceRays, 1, kMaxRays);
  for (uint32_t l : a.lights) checkRange("--lights", l, 0, kMaxLights);
  std::vector<Preset> presets;
  for (const std::string& p : a.presets.empty() ? std::vector<std::string>{a.preset} : a.presets) {
    auto parsed = parsePreset(p);
    if (!parsed)
      throw Error("unknown preset '" + p + "' (known: fast, balanced, quality, reference)");
    presets.push_back(*parsed);
  }
  std::vector<bool> ssrModes;  // true: Hi-Z
  for (const std::string& m : a.ssr.empty() ? std::vector<std::string>{"hiz"} : a.ssr) {
    if (m != "hiz" && m != "linear") throw Error("unknown --ssr mode '" + m + "' (hiz, linear)");
    ssrModes.push_back(m == "hiz");
  }
  std::vector<LightingMode> modes;
  for (const std::string& m : a.modes) modes.push_back(parseMode(m));
  const std::vector<CullingMode> cullingModes = parseCullingModes(a.lighting);
  const std::vector<uint32_t> guardBands =
      a.lighting.guardBands.empty() ? std::vector<uint32_t>{0} : a.lighting.guardBands;
  // The floor kernels are sized for the view (floor_bench.cpp), not the enlarged image.
  if (a.floor && std::any_of(guardBands.begin(), guardBands.end(), [](uint32_t m) { return m; }))
    throw Error("--floor with --guard-band: the floor kernels are sized for the view, not the "
                "band's enlarged image (not built); run the floors without a band");
  if (!a.json.empty()) checkOutputs({{a.json, "--json"}});
  auto ctx = makeContext();
  // --floor: the device bandwidth for the bandwidth floor, measured once (GPU only).
  const double bandwidth = a.floor ? floorBandwidth(*ctx) : 0.0;
  JsonWriter j;
  j.beginObject();
  j.value("device", ctx->deviceName()).value("driver", ctx->driverInfo());
  j.value("host_heap_kept", ctx->hostHeapKept());
  if (a.floor) j.value("bandwidth_gbps", bandwidth);
  j.beginArray("runs");
  std::printf("%-10s %-9s %-8s %6s %10s  %s\n", "scene", "preset", "mode", "lights", "frame_ms",
              "passes (median GPU ms)");
  // --lights sizes the demo scene; a glTF file brings its own lights (one pass).
  const std::vector<uint32_t> lightCounts =
      a.scene.scene.empty() ? a.lights : std::vector<uint32_t>{0};
  for (uint32_t requested : lightCounts) {
    SceneArgs sa = a.scene;
    sa.lights = requested;
    Scene scene = loadScene(sa);
    // This scene's world-unit knobs (scaleToScene); the AO reference uses the same radius.
    const Settings base = [&] {
      Settings s = unscaled;
      scaleToScene(s, scene, a.lighting);
      return s;
    }();
    const uint32_t lights = uint32_t(scene.lights.size());
    Camera camera = pickCamera(scene, sa.camera);
    // The reference for rgb_rmse_vs_forward: one forward frame, masked by opaque depth.
    // The AO reference: Embree rays from the G-buffer's surfaces, same radius.
    Frame forwardFrame, depthFrame;
    ImageData aoReference;
    if (a.reference) {
      Settings fs = base;
      fs.mode = LightingMode::Forward;
      forwardFrame = Renderer(ctx, fs).render(scene, camera);
      Settings ds = base;
      ds.mode = LightingMode::Deferred;
      ds.ssao.enabled = false;
      ds.ssr.enabled = false;
      ds.aovs = AovSet::of({Aov::Depth, Aov::Normal, Aov::Roughness});
      // Depth and normals do not depend on the lights; with shadows the frame keeps them, for
      // the lights it shadows (Stats::shadowedLights: the reflection reference's shadow rays).
      Scene unlit = scene;
      if (!ds.shadows.enabled) unlit.lights.clear();
      depthFrame = Renderer(ctx, ds).render(unlit, camera);
      if (base.ssao.enabled && base.mode != LightingMode::Forward)
        aoReference = reference::AoReference(scene).aoImage(camera, *depthFrame.find(Aov::Depth),
                                                            *depthFrame.find(Aov::Normal),
                                                            base.ssao.radius, a.referenceRays);
    }
    MinificationReport minification;
    if (a.reference) {
      minification = minificationReport(ctx, scene, camera, base);
      std::printf("%-10s minification (direct light vs mip 0, 16 x 16 samples per pixel), energy ratio "
                  "/ relative RMSE:",
                  scene.name.c_str());
      for (size_t i = 0; i < kSpecularAaModes.size(); ++i)
        std::printf("%s %s %.4f / %.4f", i ? "," : "",
                    std::string(toString(kSpecularAaModes[i])).c_str(),
                    minification.modes[i].energyRatio, minification.modes[i].relativeRmse);
      std::printf("\n");
      for (const MinificationReport::Mask& m : minification.masks)
        std::printf("%-10s alpha coverage '%s': level 0 %.4f, max drift over mips 1..6 %.4f "
                    "plain, %.4f preserving (built in %.2f ms)\n",
                    scene.name.c_str(), m.material.c_str(), m.level0, m.driftPlain, m.driftKept,
                    m.buildMs);
    }
    RefractionReport refraction;
    if (a.reference) {
      refraction = refractionReport(ctx, scene, camera, base, *depthFrame.find(Aov::Depth));
      auto print = [&](const RefractionReport& r, const std::string& what) {
        std::printf("%-10s refraction%s (slab model vs rays traced through the glass, %u px): "
                    "visible %.3f hidden %.3f off-screen %.3f miss %.3f internal %.3f; where "
                    "visible, shift %.2f px mean (p95 %.2f), colour RMSE %.4f; sphere chord "
                    "%.2f px, %.4f\n",
                    scene.name.c_str(), what.c_str(), r.pixels, r.visible, r.hidden, r.offScreen,
                    r.miss, r.internal, r.meanShiftPx, r.p95ShiftPx, r.colorRmse,
                    r.chordMeanShiftPx, r.chordColorRmse);
      };
      if (refraction.measured) print(refraction, "");
      if (refraction.perMaterial.size() > 1)
        for (const RefractionReport& m : refraction.perMaterial) print(m, " '" + m.material + "'");
    }
    reference::ReflectionReference reflectionRef;
    if (a.reference && base.ssr.enabled) {
      // The hits are lit like the frame: shadowed for the lights it shadows, only those.
      PackedLights packed = packLights(scene.lights, base.lightCutoff);
      reference::markShadowedLights(packed, scene.lights, depthFrame.stats.shadowedLights);
      reflectionRef = reference::ReflectionTracer(scene).trace(
          camera, *depthFrame.find(Aov::Depth), *depthFrame.find(Aov::Normal),
          *depthFrame.find(Aov::Roughness), base.ssr.roughnessCutoff, packed,
          referenceAmbient(base));
    }
    // The shadow reference: one shadow ray per shadowed light per pixel, traced once per set
    // of shadowed lights (the set follows the camera and ShadowSettings::localLights).
    std::unique_ptr<reference::ShadowTracer> shadowTracer;
    std::map<std::vector<uint32_t>, reference::ShadowVisibility> shadowRefs;
    auto shadowReference =
        [&](const Settings& st,
            const std::vector<uint32_t>& shadowed) -> const reference::ShadowVisibility& {
      auto it = shadowRefs.find(shadowed);
      if (it != shadowRefs.end()) return it->second;
      if (!shadowTracer) shadowTracer = std::make_unique<reference::ShadowTracer>(scene);
      PackedLights packed = packLights(scene.lights, st.lightCutoff);
      reference::markShadowedLights(packed, scene.lights, shadowed);
      return shadowRefs
          .emplace(shadowed, shadowTracer->image(camera, *depthFrame.find(Aov::Depth),
                                                 *depthFrame.find(Aov::Normal), packed))
          .first->second;
    };
    for (bool hiz : ssrModes)
      for (Preset preset : presets)
        for (LightingMode mode : modes)
          for (uint32_t guardBand : guardBands)
          for (CullingMode culling : cullingModes) {
          // Culling modes apply to tiled frames only: the other modes run once.
          if (mode != LightingMode::Tiled && culling != cullingModes.front()) continue;
          Settings settings = base;
          applyPreset(settings, preset);
          // The preset sets the defaults; a knob given on the command line still wins (the
          // preset loop used to reset them, so --shadow-size and friends did nothing here).
          const LightingArgs& l = a.lighting;
          if (l.ssaoRays) settings.ssao.rays = *l.ssaoRays;
          if (l.ssaoSteps) settings.ssao.steps = *l.ssaoSteps;
          if (l.shadowSize) settings.shadows.mapSize = *l.shadowSize;
          if (l.shadowCascades) settings.shadows.cascades = *l.shadowCascades;
          if (l.shadowPcf) settings.shadows.pcf = *l.shadowPcf;
          settings.mode = mode;
          settings.culling = culling;
          settings.ssr.hiz = hiz;
          settings.guardBand = guardBand;
          const bool ssrMeasured = a.reference && !reflectionRef.cls.empty() &&
                                   mode != LightingMode::Forward && settings.ssr.enabled;
          settings.ssr.readHits = ssrMeasured;
          const bool aoError = a.reference && !aoReference.pixels.empty() &&
                               mode != LightingMode::Forward && settings.ssao.enabled;
          if (aoError) settings.aovs.add(Aov::Ao);
          if (ssrMeasured) settings.aovs.add(Aov::Reflection);
          // Shadow visibility (omitted, with a note, when no light gets a map).
          const bool shadowAsked =
              a.reference && settings.shadows.enabled && mode != LightingMode::Forward;
          if (shadowAsked) settings.aovs.add(Aov::Shadow);
          settings.aovs.bits |= AovSet::kAllAvailable;  // SSR may not be planned: no error
          // --floor: the depth tells the shading floor which pixels the frame shaded.
          if (a.floor) settings.aovs.add(Aov::Depth);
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
          // The floors run right after the frames, in this process, with the same repeats.
          std::map<std::string, FloorRow> floors;
          if (a.floor)
            floors = measureFloors(*ctx, renderer, settings, last, scene, camera, a.repeats,
                                   bandwidth);
          // The culling metrics (docs/lighting.md, "Culling modes"): one more frame, untimed,
          // with its tile lists and depth read back, against brute force over every light.
          const bool culled = !last.tiles.counts.empty();
          reference::CullingMetrics cull;
          if (culled) {
            Settings ms = settings;
            ms.readTileLists = true;
            ms.aovs = AovSet::of({Aov::Depth});
            const Frame f = Renderer(ctx, ms).render(scene, camera);
            cull = reference::cullingMetrics(camera, *f.find(Aov::Depth), f.tiles,
                                             packLights(scene.lights, ms.lightCutoff), true);
          }
          std::map<std::string, double> medians;
          j.beginObject();
          j.value("scene", scene.name).value("width", a.width).value("height", a.height);
          j.value("mode", toString(mode)).value("preset", toString(preset));
          if (mode == LightingMode::Tiled) j.value("culling", toString(culling));
          j.value("guard_band", guardBand);
          j.value("ssr_mode", hiz ? "hiz" : "linear");
          j.value("ssao", settings.ssao.enabled ? std::to_string(settings.ssao.rays) + "x" +
                                                      std::to_string(settings.ssao.steps)
                                                : std::string("off"));
          j.value("lights", lights).value("repeats", a.repeats);
          j.beginObject("frame_ms").value("median", fsum.median).value("min", fsum.min);
          j.value("max", fsum.max).endObject();
          j.beginObject("passes");
          std::string table = ssrModes.size() > 1 ? std::string(hiz ? "[hiz] " : "[linear] ") : "";
          if (guardBands.size() > 1) table += "[band " + std::to_string(guardBand) + "] ";
          for (const PassTiming& t : last.stats.passes) {
            Summary ps = summarize(passMs[t.name]);
            medians[t.name] = ps.median;
            j.beginObject(t.name).value("median_ms", ps.median).value("min_ms", ps.min);
            j.value("max_ms", ps.max);
            if (a.floor) {
              // null where the pass has no floor ("floor" says why) or, for the bandwidth
              // floor, on a CPU device.
              const FloorRow& f = floors.at(t.name);
              j.value("floor_ms", f.floorMs).value("ratio", ps.median / f.floorMs);
              j.value("bandwidth_floor_ms", f.bandwidthMs).value("floor", f.definition);
              if (std::isfinite(f.floorMs))
                j.value("floor_bytes", f.bytes).value("floor_operations", f.operations);
            }
            j.endObject();
            char buf[96];
            std::snprintf(buf, sizeof buf, "%s %.2f  ", t.name.c_str(), ps.median);
            table += buf;
          }
          j.endObject();
          j.beginObject("counters");
          j.value("bytes_allocated", last.stats.bytesAllocated);
          j.value("scene_bytes", last.stats.sceneBytes);
          j.value("guard_band_bytes", last.stats.guardBandBytes);
          j.value("guard_band_bytes_aliased", last.stats.guardBandBytesAliased);
          j.value("triangles", last.stats.triangles);
          for (const char* key :
               {"lights_per_tile_mean", "lights_per_tile_max", "tile_overflows"}) {
            auto it = last.stats.counters.find(key);
            j.value(key, it != last.stats.counters.end() ? it->second : 0.0);
          }
          j.endObject();
          if (culled) {
            j.beginObject("culling_metrics");
            j.value("pixels", cull.pixels);
            j.value("lights_evaluated_per_pixel", cull.lightsPerPixel());
            j.value("lights_reaching_per_pixel", cull.necessaryPerPixel());
            j.value("lights_per_pixel_tile_oracle", cull.tileOraclePerPixel());
            j.value("pixel_false_positive_rate", cull.pixelFalsePositiveRate());
            j.value("tile_false_positive_rate", cull.tileFalsePositiveRate());
            j.value("listed_light_tile_pairs", cull.listed);
            j.value("false_negatives", cull.falseNegatives);
            j.endObject();
            char buf[200];
            std::snprintf(buf, sizeof buf,
                          "[%s] lights/px %.2f (tile oracle %.2f, reaching %.2f) fp/px %.1f%% "
                          "fp/tile %.1f%% fn %llu  ",
                          std::string(toString(culling)).c_str(), cull.lightsPerPixel(),
                          cull.tileOraclePerPixel(), cull.necessaryPerPixel(), 100.0 * cull.pixelFalsePositiveRate(),
                          100.0 * cull.tileFalsePositiveRate(),
                          static_cast<unsigned long long>(cull.falseNegatives));
            table = buf + table;
          }
          if (a.reference) {
            const double rmse =
                mode == LightingMode::Forward
                    ? 0.0
                    : relativeRmse(last.beauty, forwardFrame.beauty, *depthFrame.find(Aov::Depth));
            j.beginObject("error").value("rgb_rmse_vs_forward", rmse);
            writeMinification(j, minification);
            writeRefraction(j, refraction);
            char buf[160];
            std::snprintf(buf, sizeof buf, "rgb_rmse_vs_forward %.2e", rmse);
            table += buf;
            if (ssrMeasured && !last.reflectionHits.pixels.empty()) {
              const SsrError e = ssrError(last, reflectionRef, *depthFrame.find(Aov::Roughness));
              j.value("ssr_recall", e.recall).value("ssr_precision", e.precision);
              j.value("ssr_color_rmse", e.colorRmse).value("ssr_mean_iterations", e.meanIterations);
              j.beginObject("ssr_within_0.1");
              for (int c = 0; c < SsrError::kCases; ++c)
                j.beginObject(caseName(c)).value("share", e.within[c])
                    .value("pixels", uint64_t(e.pixels[c])).endObject();
              j.endObject();
              std::snprintf(
                  buf, sizeof buf,
                  "  ssr_recall %.3f ssr_precision %.3f ssr_color_rmse %.3f iterations %.1f",
                  e.recall, e.precision, e.colorRmse, e.meanIterations);
              table += buf;
              table += "  within 0.1:";
              for (int c = 0; c < SsrError::kCases; ++c) {
                std::snprintf(buf, sizeof buf, " %s %.2f (%zu)", caseName(c), e.within[c],
                              e.pixels[c]);
                table += buf;
              }
            }
            const double translucent = translucentRmse(ctx, scene, camera, settings, last);
            if (translucent >= 0.0) {
              j.value("translucent_rmse_vs_all_lights", translucent);
              std::snprintf(buf, sizeof buf, "  translucent_rmse_vs_all_lights %.2e", translucent);
              table += buf;
            }
            if (shadowAsked && last.find(Aov::Shadow)) {
              const reference::ShadowError e = reference::shadowError(
                  *last.find(Aov::Shadow), shadowReference(settings, last.stats.shadowedLights));
              j.value("shadow_mae", e.mae).value("shadow_wrong", e.wrong);
              j.value("shadow_acne", e.acne).value("shadow_peter_panning", e.peterPanning);
              j.value("shadow_edge", e.edge).value("shadow_missed", e.missed);
              j.value("shadow_pixels", uint64_t(e.pixels));
              std::snprintf(buf, sizeof buf,
                            "  shadow_mae %.4f wrong %.4f (acne %.4f peter-panning %.4f edge "
                            "%.4f missed %.4f)",
                            e.mae, e.wrong, e.acne, e.peterPanning, e.edge, e.missed);
              table += buf;
            }
            if (aoError) {
              const reference::AoError e = reference::aoError(*last.find(Aov::Ao), aoReference,
                                                              *depthFrame.find(Aov::Depth));
              j.value("ao_mae", e.mae).value("ao_rmse", e.rmse);
              j.value("ao_mae_halo", e.haloMae).value("ao_mae_border", e.borderMae);
              std::snprintf(buf, sizeof buf, "  ao_mae %.4f ao_rmse %.4f halo %.4f border %.4f",
                            e.mae, e.rmse, e.haloMae, e.borderMae);
              table += buf;
            }
            j.endObject();
          }
          j.endObject();
          std::printf("%-10s %-9s %-8s %6u %10.2f  %s\n", scene.name.c_str(),
                      std::string(toString(preset)).c_str(), std::string(toString(mode)).c_str(),
                      lights, fsum.median, table.c_str());
          if (a.floor) printFloors(last.stats.passes, medians, floors, fsum.median);
          std::fflush(stdout);
        }
  }
  j.endArray();
  j.endObject();
  if (!a.json.empty()) writeText(a.json, j.str());
  std::printf(
      "(%ux%u, GPU ms from timestamps, medians of %u repeats after one warm-up frame; "
      "%s%s)\n",
      a.width, a.height, a.repeats, ctx->deviceName().c_str(),
      ctx->hostHeapKept() ? "; host heap kept (GLOAM_KEEP_HOST_HEAP)" : "");
  if (a.floor) {
    if (std::isfinite(bandwidth))
      std::printf("(floors: same repeats, medians; bw ms = bytes / %.1f GB/s, measured by a "
                  "256 MiB buffer copy)\n",
                  bandwidth);
    else
      std::printf("(floors: same repeats, medians; no bandwidth floor on a CPU device: its "
                  "passes are bound by shader instructions, docs/benchmarks.md)\n");
  }
  return validationExitCode(*ctx);
}

}  // namespace gloam::cli
