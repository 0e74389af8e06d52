#include "gloam/frame_plan.hpp"

#include <algorithm>
#include <cstdio>
#include <string>

#include "gloam/error.hpp"
#include "passes/depth_pyramid_pass.h"
#include "passes/gbuffer_pass.h"
#include "passes/light_culling_pass.h"
#include "passes/shading_pass.h"
#include "passes/ssao_pass.h"

namespace gloam {

std::string_view toString(PassId p) {
  switch (p) {
    case PassId::Shadows:
      return "shadows";
    case PassId::GBuffer:
      return "gbuffer";
    case PassId::Forward:
      return "forward";
    case PassId::EmissiveCopy:
      return "emissive_copy";
    case PassId::DepthBack:
      return "depth_back";
    case PassId::DepthPyramid:
      return "depth_pyramid";
    case PassId::LightCulling:
      return "light_culling";
    case PassId::Ssao:
      return "ssao";
    case PassId::SsaoBlur:
      return "ssao_blur";
    case PassId::AoTemporal:
      return "ao_temporal";
    case PassId::SsrTemporal:
      return "ssr_temporal";
    case PassId::History:
      return "history";
    case PassId::Shading:
      return "shading";
    case PassId::LightVolumes:
      return "light_volumes";
    case PassId::Reflections:
      return "reflections";
    case PassId::Composite:
      return "composite";
    case PassId::Refraction:
      return "refraction";
    case PassId::Translucent:
      return "translucent";
    case PassId::Tonemap:
      return "tonemap";
    case PassId::View:
      return "debug_view";
  }
  return "?";
}

bool FramePlan::has(PassId p) const {
  return std::find(passes.begin(), passes.end(), p) != passes.end();
}

namespace {

// Why an AOV cannot come out of this plan; empty: it can.
std::string missingProducer(Aov a, const FramePlan& p, LightingMode mode) {
  const bool gbuffer = p.has(PassId::GBuffer);
  switch (a) {
    case Aov::Beauty:
      return {};
    case Aov::Ao:
    case Aov::AoRaw:
      if (!p.has(PassId::Ssao)) return gbuffer ? "SSAO is off" : "the forward mode has no SSAO";
      return {};
    case Aov::Reflection:
      if (!p.has(PassId::Reflections))
        return gbuffer ? "no reflection pass (SSR off, or no surface below the roughness cutoff)"
                       : "the forward mode has no SSR";
      return {};
    case Aov::Lights:
      if (mode != LightingMode::Tiled) return "only the tiled mode culls lights per tile";
      return {};
    case Aov::Emissive:
      if (!gbuffer) return "the forward mode writes no G-buffer";
      if (!p.has(PassId::EmissiveCopy)) return "no drawn material emits (it would be all 0)";
      return {};
    case Aov::Shadow:
      if (!gbuffer) return "the forward mode has no shadow maps";
      if (!p.has(PassId::Shadows))
        return "no shadow maps (shadows off: --shadows, or no light casts onto a surface)";
      return {};
    case Aov::History:
      if (!p.has(PassId::History)) return "temporal reuse is off (or has nothing to accumulate)";
      return {};
    case Aov::Velocity:
      if (!gbuffer) return "the forward mode writes no G-buffer";
      if (!p.velocityTarget) return "no velocity target (asked for by name, or temporal with --velocity target)";
      return {};
    default:
      if (!gbuffer) return "the forward mode writes no G-buffer";
      return {};
  }
}

void checkLightingSettings(const Settings& s) {
  if (s.tileSize != 8 && s.tileSize != 16 && s.tileSize != 32)
    throw Error("tile size " + std::to_string(s.tileSize) + " is not supported (8, 16 or 32)");
  if (s.tileCapacity < 1 || s.tileCapacity > 65536)
    throw Error("tile capacity " + std::to_string(s.tileCapacity) + " is out of range (1..65536)");
  if (!(s.exposure > 0.0f) || !(s.exposure < 1e30f))
    throw Error("exposure must be a positive finite number");
  if (s.refractionLevels > 12)
    throw Error("refraction levels " + std::to_string(s.refractionLevels) +
                " is out of range (0 off, 1..12)");
  if (s.translucentLights > 1024)
    throw Error("translucent light count " + std::to_string(s.translucentLights) +
                " is out of range (0..1024)");
  if (!(s.lightCutoff > 0.0f) || !(s.lightCutoff < 1e30f))
    throw Error("light cutoff must be a positive finite number");
}

// " (material 3 'Glass': roughness down to 0.04 ...)": which material made a pass necessary
// (SceneFeatures names it), for the plan's notes and --stats.
std::string because(const std::string& material) {
  return material.empty() ? std::string() : " (" + material + ")";
}

}  // namespace

FramePlan planFrame(const SceneFeatures& f, const Settings& s, const DeviceLimits& limits) {
  validate(s, limits.maxImageDimension2D);
  checkLightingSettings(s);
  FramePlan plan;
  uint32_t w = s.width, h = s.height;  // the internal extent once the guard band is decided
  const uint32_t localLights = f.localLights;  // directional lights are never culled
  // A pixel's light loops must fit the device's loop limit (llvmpipe's 65535 iterations per
  // shader invocation), or the lights past it would be skipped without a word.
  if (limits.maxShaderLoopIterations > 0) {
    const bool tiled = s.mode == LightingMode::Tiled;
    const uint64_t perPixel =
        tiled ? uint64_t(f.directionalLights) + std::min<uint64_t>(s.tileCapacity, localLights)
        : s.mode == LightingMode::Volumes ? uint64_t(f.directionalLights)
                                          : uint64_t(f.lights);
    constexpr uint64_t kReserve = 1024;  // the other loops: contact marches, shadow filters
    if (perPixel + kReserve > limits.maxShaderLoopIterations)
      throw Error(std::to_string(perPixel) + " light evaluations per pixel in the " +
                  std::string(toString(s.mode)) + " mode exceed what this device runs in one " +
                  "shader invocation (" + std::to_string(limits.maxShaderLoopIterations) +
                  " loop iterations in all, more than " +
                  std::to_string(limits.maxShaderLoopIterations - kReserve) +
                  " lights; llvmpipe ends longer loops early, which would skip lights): use " +
                  (tiled ? "a smaller tile capacity or fewer directional lights"
                         : "the tiled mode or fewer lights"));
  }
  // Compute passes run 8x8 work groups; culling one group per tile.
  const uint64_t groupsX = (w + 7) / 8, groupsY = (h + 7) / 8;
  if (groupsX > limits.maxComputeWorkGroupCount[0] || groupsY > limits.maxComputeWorkGroupCount[1])
    throw Error("image size " + std::to_string(w) + "x" + std::to_string(h) +
                " needs more compute work groups than this device allows (" +
                std::to_string(limits.maxComputeWorkGroupCount[0]) + "x" +
                std::to_string(limits.maxComputeWorkGroupCount[1]) + ")");

  if (s.mode == LightingMode::Forward) {
    // The conventional baseline: geometry shaded once per fragment with every light.
    plan.passes.push_back(PassId::Forward);
    if (s.guardBand > 0)
      plan.notes.push_back("guard band dropped: the forward mode has no SSAO or SSR to read it");
    plan.notes.push_back("forward: every fragment evaluates all " + std::to_string(f.lights) +
                         " lights");
    if (s.shadows.enabled) plan.notes.push_back("shadows: not in the forward mode (no maps)");
    if (s.depthLayers == 2)
      plan.notes.push_back("depth layers 2: not in the forward mode (no SSAO or SSR)");
  } else {
    // G-buffer: rasterize opaque and masked surfaces once; lighting reads it.
    if (limits.maxColorAttachments < 4)
      throw Error("the G-buffer pass needs 4 colour attachments; this device allows " +
                  std::to_string(limits.maxColorAttachments));
    plan.passes.push_back(PassId::GBuffer);
    if (s.gbuffer == GBufferPrecision::High)
      plan.notes.push_back("g-buffer: high precision (16-bit colour/material, float normal)");
    // Emissive is only in the HDR target until shading adds light: keep a copy of it for the
    // emissive view and AOV.
    // When no drawn material can emit (factor x strength x the emissive texture's largest
    // texel is 0), the copy would be all 0: it runs only for an explicit request then (the
    // emissive view, or --aov emissive), not for --aov all.
    const bool explicitEmissive =
        s.view == View::Emissive ||
        (s.aovs.has(Aov::Emissive) && (s.aovs.bits & AovSet::kAllAvailable) == 0);
    // Motion vectors: for the temporal passes when draws move (or when asked for), and for
    // the velocity AOV asked for by name (not for "all": a fifth attachment no one reads).
    const bool temporalAo = s.ssao.enabled && s.ssao.radius > 0.0f && s.temporal.ao;
    const bool temporalSsr =
        s.ssr.enabled && f.minRoughness < s.ssr.roughnessCutoff && s.temporal.ssr;
    const bool temporal = temporalAo || temporalSsr;
    const VelocitySource vs = s.temporal.velocity;
    const bool velocityAsked =
        s.aovs.has(Aov::Velocity) && (s.aovs.bits & AovSet::kAllAvailable) == 0;
    plan.velocityTarget = velocityAsked || (temporal && (vs == VelocitySource::Target ||
                                                         (vs == VelocitySource::Auto && f.moving)));
    if (plan.velocityTarget && limits.maxColorAttachments < 5)
      throw Error("motion vectors need a fifth G-buffer attachment; this device allows " +
                  std::to_string(limits.maxColorAttachments) + " (use --velocity depth)");
    if (temporal) {
      plan.notes.push_back(
          std::string("temporal: ") + (temporalAo ? "AO" : "") +
          (temporalAo && temporalSsr ? " and " : "") + (temporalSsr ? "SSR" : "") +
          " accumulated over up to " + std::to_string(s.temporal.maxHistory) +
          " frames, motion " +
          (plan.velocityTarget ? "from the G-buffer's velocity target"
                               : "rebuilt from depth and the previous camera (no draw moves)"));
    }
    if (s.aovs.has(Aov::Emissive) || s.view == View::Emissive) {
      if (f.emissive || explicitEmissive) {
        plan.passes.push_back(PassId::EmissiveCopy);
        plan.notes.push_back("emissive: the HDR target copied after the G-buffer pass" +
                             (f.emissive ? because(f.emissiveMaterial)
                                         : std::string(" (no drawn material emits: all 0)")));
      } else {
        plan.notes.push_back("no drawn material emits: no emissive copy");
      }
    }
    const bool cull = s.mode == LightingMode::Tiled && localLights > 0;
    // Reflections march the pyramid's full chain; culling reads only one texel per tile.
    const bool ssr = s.ssr.enabled && f.minRoughness < s.ssr.roughnessCutoff;
    // Half-resolution SSAO looks occluders up in the pyramid's first (half-size) mip.
    const bool ssao = s.ssao.enabled && s.ssao.radius > 0.0f;
    // Guard band: only where a pass looks past the view's border (SSAO's occluders, SSR's
    // hits). With temporal reuse the history is kept for the enlarged image too, so pixels
    // that enter the view from the band bring their history (docs/ssao.md, "Guard band").
    if (s.guardBand > 0) {
      if (!ssao && !ssr) {
        plan.notes.push_back("guard band dropped: neither SSAO nor SSR runs (no pass reads past "
                             "the view)");
      } else {
        // Half-resolution SSAO crops its half-size AO at M / 2: the band is rounded up to even.
        plan.guardBand = s.ssao.resolution == SsaoResolution::Half && ssao
                             ? (s.guardBand + 1) / 2 * 2
                             : s.guardBand;
        w = plan.width(s), h = plan.height(s);
        if (w > limits.maxImageDimension2D || h > limits.maxImageDimension2D)
          throw Error("guard band " + std::to_string(plan.guardBand) + " px needs " +
                      std::to_string(w) + "x" + std::to_string(h) + " images, over this device's " +
                      std::to_string(limits.maxImageDimension2D) + " per side: use a smaller band");
        if ((w + 7) / 8 > limits.maxComputeWorkGroupCount[0] ||
            (h + 7) / 8 > limits.maxComputeWorkGroupCount[1])
          throw Error("guard band " + std::to_string(plan.guardBand) + " px: " +
                      std::to_string(w) + "x" + std::to_string(h) +
                      " needs more compute work groups than this device allows");
        plan.notes.push_back(
            "guard band: " + std::to_string(plan.guardBand) + " px, G-buffer to SSR over " +
            std::to_string(w) + "x" + std::to_string(h) + ", outputs the centre " +
            std::to_string(s.width) + "x" + std::to_string(s.height) +
            (plan.guardBand != s.guardBand ? " (rounded up to even for half-resolution SSAO)"
                                           : "") +
            " (for " + (ssao && ssr ? "SSAO and SSR" : ssao ? "SSAO" : "SSR") + ")");
      }
    }
    const bool ssaoHalf = ssao && s.ssao.resolution == SsaoResolution::Half;
    // Second depth layer: only a consumer makes it worth a second raster of the scene. SSAO
    // at half resolution marches the pyramid, which has no second layer.
    if (s.depthLayers == 2) {
      const bool ssaoFull = ssao && !ssaoHalf;
      if (ssaoFull || ssr) {
        plan.passes.push_back(PassId::DepthBack);
        plan.notes.push_back(
            "depth layers 2: nearest back faces into a second D32 depth image (" +
            std::to_string(uint64_t(w) * h * 4) + " bytes) for " +
            (ssaoFull && ssr ? "SSAO and SSR" : ssaoFull ? "SSAO" : "SSR") +
            (ssaoHalf ? " (half-resolution SSAO keeps the constant range)" : ""));
      } else {
        plan.notes.push_back(std::string("depth layers 2: no second layer (") +
                             (ssaoHalf ? "SSAO at half resolution does not read it, "
                                       : ssao ? "" : "SSAO off, ") +
                             "no SSR)");
      }
    }
    if (cull || ssr || ssaoHalf) {
      const uint32_t full = DepthPyramidPass::fullChainLevels(w, h);
      plan.pyramidLevels = ssr ? full
                           : cull
                               ? std::min(full, LightCullingPass::pyramidLevelFor(s.tileSize) + 1)
                               : 1u;
      plan.passes.push_back(PassId::DepthPyramid);
      plan.notes.push_back("depth pyramid: " + std::to_string(plan.pyramidLevels) + " mips" +
                           (ssr    ? " (full chain for reflections)"
                            : cull ? " (culling only)"
                                   : " (half-resolution SSAO only)"));
      // The Hi-Z march's one fetch per iteration: the closest chain from full resolution, a
      // copy of the depth below the pyramid (2x the base size per axis), where it fits.
      if (ssr && s.ssr.hiz && s.ssr.fullResPyramid) {
        const uint32_t fw = DepthPyramidPass::fullResSize(w),
                       fh = DepthPyramidPass::fullResSize(h);
        plan.pyramidFullRes =
            fw <= limits.maxImageDimension2D && fh <= limits.maxImageDimension2D;
        plan.notes.push_back(
            plan.pyramidFullRes
                ? "depth pyramid: closest chain from full resolution for the Hi-Z march (" +
                      std::to_string(fw) + "x" + std::to_string(fh) + " R32F mip 0, " +
                      std::to_string(uint64_t(fw) * fh * 4) + " bytes)"
                : "depth pyramid: a full-resolution closest chain (" + std::to_string(fw) + "x" +
                      std::to_string(fh) + ") exceeds this device's " +
                      std::to_string(limits.maxImageDimension2D) +
                      " per side: the Hi-Z march reads the depth buffer at level 0 instead");
      }
    }
    if (cull) {
      plan.passes.push_back(PassId::LightCulling);
      plan.tiledShading = true;
      plan.tileBufferBytes =
          LightCullingPass::tileBufferBytes(w, h, s.tileSize, s.tileCapacity, s.culling);
      if (plan.tileBufferBytes > limits.maxStorageBufferRange)
        throw Error("tile light lists for " + std::to_string(w) + "x" + std::to_string(h) +
                    " with " + std::to_string(s.tileSize) + " px tiles and capacity " +
                    std::to_string(s.tileCapacity) + " need " +
                    std::to_string(plan.tileBufferBytes >> 20) + " MiB, over this device's " +
                    std::to_string(limits.maxStorageBufferRange >> 20) +
                    " MiB storage-buffer range: use larger tiles or a smaller capacity");
      plan.notes.push_back("tiled: " + std::to_string(s.tileSize) + " px tiles, " +
                           std::string(toString(s.culling)) + " culling");
    } else if (s.mode == LightingMode::Tiled) {
      plan.notes.push_back("no point or spot lights: no culling");
    } else if (s.mode == LightingMode::Volumes) {
      if (s.shadows.enabled)
        throw Error("the volumes mode draws its lights without shadow maps: use deferred or "
                    "tiled with shadows");
      if (s.ssr.diffuseOnly)
        throw Error("the volumes mode has no diffuse-only image for SSR: use deferred or tiled");
      plan.notes.push_back("volumes: each of " + std::to_string(localLights) +
                           " point/spot lights draws its screen bounds additively; " +
                           std::to_string(f.directionalLights) +
                           " directional lights in the shading pass");
    } else {
      plan.notes.push_back("deferred: every pixel evaluates all " + std::to_string(f.lights) +
                           " lights");
    }
    // SSAO: ambient visibility from depth + normals, multiplied into the ambient term.
    if (ssao) {
      plan.passes.push_back(PassId::Ssao);
      if (s.ssao.blur) plan.passes.push_back(PassId::SsaoBlur);
      if (temporalAo) plan.passes.push_back(PassId::AoTemporal);
      char radius[32];
      std::snprintf(radius, sizeof radius, "%g", double(s.ssao.radius));
      plan.notes.push_back("ssao: " + std::to_string(s.ssao.rays) + " rays x " +
                           std::to_string(s.ssao.steps) + " steps, radius " + radius +
                           (s.ssao.noise ? ", 4x4 noise" : "") +
                           (ssaoHalf      ? ", half resolution, depth-aware upsample"
                            : s.ssao.blur ? ", bilateral blur"
                                          : ", no blur"));
    } else {
      plan.notes.push_back("SSAO off: the AO input is 1");
    }
    // Shadows: maps only for lights that cast them onto surfaces the G-buffer holds.
    const ShadowSettings& sh = s.shadows;
    const uint32_t surfaces = f.opaqueDraws + f.maskDraws;
    if (sh.enabled) {
      // Only lights not marked Light::Shadow::Never count.
      const uint32_t castingDirectional =
          f.directionalLights - std::min(f.directionalLights, f.neverShadowDirectional);
      const uint32_t castingLocal = f.localLights - std::min(f.localLights, f.neverShadowLocal);
      const uint32_t castingSpots = f.spotLights - std::min(f.spotLights, f.neverShadowSpots);
      const uint32_t cascades = castingDirectional > 0 ? sh.cascades : 0;
      // Spot or point lights, chosen per frame: each slot reserves a cube's 6 maps when a
      // point light could take it.
      const uint32_t locals = std::min(sh.localLights, castingLocal);
      const uint32_t perLocal = castingLocal > castingSpots ? 6u : 1u;
      const uint32_t maps = cascades + locals * perLocal;
      if (surfaces == 0) {
        plan.notes.push_back("shadows: no opaque or masked surface to receive them: no maps");
      } else if (maps == 0) {
        const uint32_t never = f.neverShadowDirectional + f.neverShadowLocal;
        plan.notes.push_back(
            castingLocal > 0
                ? "shadows: 0 spot/point lights asked for "
                  "(ShadowSettings::localLights) and no directional light: no maps"
            : never > 0 ? "shadows: every light is marked to cast none (gloam_shadow false): no maps"
                        : "shadows: no light: no maps");
      } else {
        const uint32_t cols = std::min(maps, 4u), rows = (maps + 3) / 4;
        if (uint64_t(cols) * sh.mapSize > limits.maxImageDimension2D)
          throw Error("a shadow atlas of " + std::to_string(cols) + " maps of " +
                      std::to_string(sh.mapSize) + " texels exceeds this device's " +
                      std::to_string(limits.maxImageDimension2D) +
                      " per side: use a smaller shadow map size");
        plan.shadowMaps = maps;
        plan.shadowCascades = cascades;
        plan.shadowLocalLights = locals;
        plan.shadowMapsPerLocal = perLocal;
        plan.shadowAtlasWidth = cols * sh.mapSize;
        plan.shadowAtlasHeight = rows * sh.mapSize;
        plan.passes.push_back(PassId::Shadows);
        plan.notes.push_back(
            "shadows: " + std::to_string(maps) + " maps of " + std::to_string(sh.mapSize) +
            "^2 (" + std::to_string(cascades) + " cascades for the brightest of " +
            std::to_string(castingDirectional) + " directional lights, " +
            std::to_string(locals) + " of " + std::to_string(castingLocal) +
            " spot/point lights" + (perLocal == 6 ? " at 6 cube faces each" : "") + "), PCF " +
            std::to_string(sh.pcf) + " texels");
      }
    }
    plan.passes.push_back(PassId::Shading);
    // The shading pass reads the lights and tile lists as texel buffers where the device's
    // texel-buffer views hold them (5 RGBA32F texels a light, a word a list entry), else as
    // storage buffers; both read the same bytes (docs/lighting.md).
    {
      const uint64_t lightTexels = 5ull * std::max<uint64_t>(1, f.lights);
      const uint64_t listTexels = plan.tileBufferBytes / 4;
      plan.texelLightReads = std::max(lightTexels, listTexels) <= limits.maxTexelBufferElements;
      if (!plan.texelLightReads)
        plan.notes.push_back(
            "shading reads lights and tile lists as storage buffers: " +
            std::to_string(std::max(lightTexels, listTexels)) + " texels of " +
            (listTexels > lightTexels ? "tile lists" : "lights") + " exceed this device's " +
            std::to_string(limits.maxTexelBufferElements) + " texel-buffer elements");
    }
    // Tiles that list no light shade without the light loop, which a CPU device runs once
    // per SIMD row even where it lists nothing (docs/lighting.md, "Empty tiles"): planned
    // where each class's tiles fit one column of work groups (8x8 groups of a tile in x,
    // tiles in y) and the list (a word per tile and class after the two dispatches) fits a
    // texel-buffer view.
    if (plan.tiledShading && s.tileClasses) {
      const uint64_t tiles =
          uint64_t((w + s.tileSize - 1) / s.tileSize) * ((h + s.tileSize - 1) / s.tileSize);
      const uint32_t groupsPerTile = (s.tileSize / 8) * (s.tileSize / 8);
      const uint64_t words = ShadingPass::tileClassWords(w, h, s.tileSize);
      const bool groups = tiles <= limits.maxComputeWorkGroupCount[1] &&
                          groupsPerTile <= limits.maxComputeWorkGroupCount[0];
      const bool texels = words <= limits.maxTexelBufferElements;
      plan.shadingTileClasses = groups && texels;
      if (plan.shadingTileClasses)
        plan.notes.push_back("shading: tiles listing no light shade without the light loop "
                             "(shading/classify, then two indirect dispatches)");
      else if (!groups)
        plan.notes.push_back("shading: every tile runs the light loop (" + std::to_string(tiles) +
                             " tiles exceed this device's " +
                             std::to_string(limits.maxComputeWorkGroupCount[1]) +
                             " work groups per dispatch in y)");
      else if (!texels)
        plan.notes.push_back("shading: every tile runs the light loop (the tile classes' " +
                             std::to_string(words) + " words exceed this device's " +
                             std::to_string(limits.maxTexelBufferElements) +
                             " texel-buffer elements)");
    }
    if (s.mode == LightingMode::Volumes && localLights > 0)
      plan.passes.push_back(PassId::LightVolumes);
    // Reflections: the lit image seen in smooth surfaces, marched through the pyramid.
    if (ssr) {
      plan.passes.push_back(PassId::Reflections);
      if (temporalSsr) plan.passes.push_back(PassId::SsrTemporal);
      plan.passes.push_back(PassId::Composite);
      plan.notes.push_back(
          std::string("ssr: ") +
          (s.ssr.hiz ? "hi-z, " + std::to_string(s.ssr.maxIterations) + " iterations"
                     : "linear, " + std::to_string(s.ssr.steps) + " steps") +
          (s.ssr.diffuseOnly ? ", diffuse only" : "") +
          (s.ssr.fallback == SsrFallback::Sky     ? ", sky where the screen has no hit"
           : s.ssr.fallback == SsrFallback::Probe ? ", a probe of the scene where the screen has no hit"
                                                  : "") +
          because(f.smoothestMaterial));
    } else if (s.ssr.enabled) {
      char cutoff[64];
      std::snprintf(cutoff, sizeof cutoff, "no surface below the reflection roughness cutoff %g",
                    double(s.ssr.roughnessCutoff));
      plan.notes.push_back(cutoff + because(f.smoothestMaterial) + ": no SSR");
    }
    if (temporal) plan.passes.push_back(PassId::History);
  }
  // Translucency: blended surfaces over the lit opaque image (no BLEND material: no pass).
  if (f.blendDraws > 0) {
    if (f.transmissionDraws > 0 && s.refractionLevels > 0) {
      plan.passes.push_back(PassId::Refraction);
      // Smooth glass reads the sharp image only: no blurred levels to build.
      plan.refractionLevels = f.maxTransmissionRoughness > 0.0f ? s.refractionLevels : 1u;
      plan.notes.push_back("refraction: " + std::to_string(f.transmissionDraws) +
                           " transmitting draws read the lit opaque image, " +
                           (plan.refractionLevels > 1
                                ? std::to_string(plan.refractionLevels) + " blur levels"
                                : std::string("no blur levels (no transmitting surface is "
                                              "rough)")) +
                           because(f.transmissionMaterial));
    } else if (f.transmissionDraws > 0) {
      plan.notes.push_back("refraction off (Settings::refractionLevels 0): " +
                           std::to_string(f.transmissionDraws) +
                           " transmitting draws are drawn as their base layer");
    }
    plan.passes.push_back(PassId::Translucent);
    plan.notes.push_back(std::to_string(f.blendDraws) +
                         (f.transmissionDraws ? " BLEND or transmitting" : " BLEND") +
                         " draws: translucent pass, at most " +
                         std::to_string(s.translucentLights) + " lights each");
  }
  // The LDR output: the tonemapped beauty, or a debug view of one AOV in its place (the
  // rest of the frame still runs where the beauty is read back; a host target that shows
  // only the view lets the frame graph cull what the view does not need).
  if (s.view == View::Beauty) {
    plan.passes.push_back(PassId::Tonemap);
  } else {
    const std::string missing = missingProducer(sourceAov(s.view), plan, s.mode);
    if (!missing.empty())
      throw Error("view '" + std::string(toString(s.view)) + "' cannot be shown: " + missing);
    if (s.view == View::DepthBack && !plan.has(PassId::DepthBack))
      throw Error("view 'depth_back' cannot be shown: no second depth layer (--depth-layers 2, "
                  "with full-resolution SSAO or SSR)");
    if (s.view == View::FallbackWeight && s.ssr.fallback == SsrFallback::None)
      throw Error("view 'fallback_weight' cannot be shown: no SSR fallback (--ssr-fallback sky "
                  "or probe)");
    if (s.view == View::Cascades && plan.shadowCascades == 0)
      throw Error("view 'cascades' cannot be shown: no cascaded shadow map (shadows off: "
                  "--shadows, no directional light, or no surface to receive it)");
    plan.passes.push_back(PassId::View);
    plan.notes.push_back("debug view: " + std::string(toString(s.view)) +
                         " instead of the tonemap");
  }

  if (f.maskDraws == 0)
    plan.notes.push_back("no MASK materials: alpha-mask variant not built");
  else
    plan.notes.push_back(std::to_string(f.maskDraws) + " MASK draws: alpha-mask variant built" +
                         because(f.maskMaterial));

  // AOVs: an explicit request for one no pass produces is an error, never a black layer.
  const bool allAvailable = (s.aovs.bits & AovSet::kAllAvailable) != 0;
  plan.aovs.add(Aov::Beauty);
  for (uint32_t i = 0; i < uint32_t(Aov::Count); ++i) {
    Aov a = Aov(i);
    if (!s.aovs.has(a) || a == Aov::Beauty) continue;
    if (a == Aov::Velocity && allAvailable && !plan.velocityTarget) continue;  // see above
    const std::string missing = missingProducer(a, plan, s.mode);
    if (missing.empty()) {
      plan.aovs.add(a);
    } else if (allAvailable) {
      plan.notes.push_back("AOV '" + std::string(toString(a)) + "' omitted: " + missing);
    } else {
      throw Error("AOV '" + std::string(toString(a)) + "' cannot be produced: " + missing);
    }
  }
  return plan;
}

}  // namespace gloam
