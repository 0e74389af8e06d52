#include "options.h"

#include <cstdio>

#include "json.h"

namespace gloam::cli {

Settings makeSettings(uint32_t w, uint32_t h, const std::string& preset, bool hdr32,
                      const LightingArgs& l) {
  // Every value is checked here, by option name, before a default could stand in for it.
  checkRange("--width", w, 1, kMaxImageSide);
  checkRange("--height", h, 1, kMaxImageSide);
  if (l.tileSize != 8 && l.tileSize != 16 && l.tileSize != 32)
    throw Error("--tile-size " + std::to_string(l.tileSize) + " must be 8, 16 or 32");
  checkRange("--tile-capacity", l.tileCapacity, 1, 65536);
  checkPositive("--exposure", l.exposure);
  if (l.aoRadius) checkPositive("--ao-radius", *l.aoRadius);
  if (l.ssrThickness) checkPositive("--ssr-thickness", *l.ssrThickness);
  if (l.ssaoRays) checkRange("--ssao-rays", *l.ssaoRays, 1, 64);
  if (l.ssaoSteps) checkRange("--ssao-steps", *l.ssaoSteps, 1, 32);
  if (l.shadowCascades) checkRange("--shadow-cascades", *l.shadowCascades, 1, 4);
  if (l.shadowPcf) checkRange("--shadow-pcf", *l.shadowPcf, 1, 7);
  if (l.shadowLights) checkRange("--shadow-lights", *l.shadowLights, 0, 4);
  if (l.shadowSize && (*l.shadowSize < 64 || *l.shadowSize > 4096 ||
                       (*l.shadowSize & (*l.shadowSize - 1)) != 0))
    throw Error("--shadow-size " + std::to_string(*l.shadowSize) +
                " must be a power of two in 64..4096");
  Settings s;
  s.width = w;
  s.height = h;
  auto p = parsePreset(preset);
  if (!p)
    throw Error("unknown preset '" + preset + "' (known: fast, balanced, quality, reference)");
  applyPreset(s, *p);
  s.hdr32 = hdr32;
  s.ssao.enabled = !l.noSsao;
  s.ssr.enabled = !l.noSsr;
  s.ssr.diffuseOnly = l.ssrDiffuseOnly;
  s.ssr.compact = !l.noSsrCompact;
  s.ssr.fullResPyramid = l.ssrFullResPyramid;
  s.tileClasses = !l.noTileClasses;
  const std::optional<SsrFallback> fallback = parseSsrFallback(l.ssrFallback);
  if (!fallback)
    throw Error("unknown --ssr-fallback '" + l.ssrFallback + "' (none, sky or probe)");
  s.ssr.fallback = *fallback;
  if (l.ssrProbe == "camera") {
    s.ssr.probeAt = ProbeAt::Camera;
  } else if (l.ssrProbe == "centre" || l.ssrProbe == "center") {
    s.ssr.probeAt = ProbeAt::Centre;
  } else {
    float at[3];
    char end = 0;
    if (std::sscanf(l.ssrProbe.c_str(), "%f,%f,%f%c", &at[0], &at[1], &at[2], &end) != 3)
      throw Error("--ssr-probe '" + l.ssrProbe + "': camera, centre or X,Y,Z (three numbers)");
    s.ssr.probeAt = ProbeAt::Position;
    for (size_t i = 0; i < 3; ++i) s.ssr.probePosition[i] = at[i];
  }
  if (l.ssrProbeSize) s.ssr.probeSize = *l.ssrProbeSize;
  if (l.depthLayers != 1 && l.depthLayers != 2)
    throw Error("--depth-layers " + std::to_string(l.depthLayers) +
                " is not supported (1: the G-buffer's depth, 2: also the nearest back faces)");
  s.depthLayers = l.depthLayers;
  if (l.aoRadius) s.ssao.radius = s.ssao.range = *l.aoRadius;
  if (l.ssrThickness) s.ssr.thickness = *l.ssrThickness;
  auto res = parseSsaoResolution(l.ssaoResolution);
  if (!res) throw Error("unknown --ssao-resolution '" + l.ssaoResolution + "' (full, half)");
  s.ssao.resolution = *res;
  for (uint32_t band : l.guardBands) checkRange("--guard-band", band, 0, kMaxImageSide);
  s.guardBand = l.guardBands.empty() ? 0u : l.guardBands.front();  // the bench runs the rest
  auto gb = parseGBufferPrecision(l.gbuffer);
  if (!gb) throw Error("unknown --gbuffer '" + l.gbuffer + "' (compact, high)");
  s.gbuffer = *gb;
  auto saa = parseSpecularAa(l.specularAa);
  if (!saa)
    throw Error("unknown --specular-aa '" + l.specularAa +
                "' (off, toksvig, geometric, toksvig+geometric)");
  s.textures.specularAa = *saa;
  if (l.coverageMips != "on" && l.coverageMips != "off")
    throw Error("unknown --coverage-mips '" + l.coverageMips + "' (on, off)");
  s.textures.coverageMips = l.coverageMips == "on";
  s.textures.mip0Only = l.mip0Only;
  const std::vector<CullingMode> culling = parseCullingModes(l);
  s.culling = culling.front();  // the bench runs the rest of a list
  if (l.ssaoRays) s.ssao.rays = *l.ssaoRays;
  if (l.ssaoSteps) s.ssao.steps = *l.ssaoSteps;
  if (l.noSsaoBlur) s.ssao.blur = false;
  if (l.noSsaoNoise) s.ssao.noise = false;
  checkRange("--history", l.history, 1, 256);
  if (l.temporal == "ao" || l.temporal == "ao,ssr" || l.temporal == "ssr,ao" || l.temporal == "on")
    s.temporal.ao = true;
  if (l.temporal == "ssr" || l.temporal == "ao,ssr" || l.temporal == "ssr,ao" || l.temporal == "on")
    s.temporal.ssr = true;
  if (l.temporal != "off" && !s.temporal.ao && !s.temporal.ssr)
    throw Error("unknown --temporal '" + l.temporal + "' (off, ao, ssr, ao,ssr or on)");
  s.temporal.maxHistory = l.history;
  s.temporal.clampSsr = !l.noSsrClamp;
  checkRange("--blur-shrink-age", l.shrinkAge, 0, 256);
  s.temporal.aoBeforeBlur = !l.aoAfterBlur;
  s.temporal.shrinkAge = l.shrinkAge;
  s.temporal.blurTiles = !l.noAoBlurTiles;
  s.temporal.fusedResolve = !l.noFusedResolve;
  auto vel = parseVelocitySource(l.velocity);
  if (!vel) throw Error("unknown --velocity '" + l.velocity + "' (auto, target, depth)");
  s.temporal.velocity = *vel;
  s.shadows.enabled = l.shadows;
  if (l.shadowSize) s.shadows.mapSize = *l.shadowSize;
  if (l.shadowCascades) s.shadows.cascades = *l.shadowCascades;
  if (l.shadowPcf) s.shadows.pcf = *l.shadowPcf;
  if (l.shadowLights) s.shadows.localLights = *l.shadowLights;
  checkRange("--contact-steps", l.contactSteps, 0, 32);
  s.shadows.contactSteps = l.contactSteps;
  checkRange("--refraction-levels", l.refractionLevels, 0, 12);
  s.refractionLevels = l.refractionLevels;
  s.tileSize = l.tileSize;
  s.tileCapacity = l.tileCapacity;
  s.exposure = l.exposure;
  validate(s, ~0u);  // the size against the device's limits when the frame is planned
  return s;
}

std::vector<CullingMode> parseCullingModes(const LightingArgs& l) {
  std::vector<CullingMode> out;
  for (const std::string& name : l.culling) {
    auto m = parseCullingMode(name);
    if (!m) throw Error("unknown --culling '" + name + "' (bounds, mask, boxes)");
    out.push_back(*m);
  }
  if (out.empty()) out.push_back(Settings{}.culling);
  return out;
}

void scaleToScene(Settings& s, const Scene& scene, const LightingArgs& l) {
  gloam::scaleToScene(s, scene.features().size);
  if (l.aoRadius) s.ssao.radius = s.ssao.range = *l.aoRadius;
  if (l.ssrThickness) s.ssr.thickness = *l.ssrThickness;
}

LightingMode parseMode(const std::string& name) {
  auto m = parseLightingMode(name);
  if (!m) throw Error("unknown mode '" + name + "' (known: forward, deferred, tiled, volumes)");
  return *m;
}

View parseViewName(const std::string& name) {
  if (auto v = parseView(name)) return *v;
  std::string known;
  for (uint32_t i = 0; i < uint32_t(View::Count); ++i)
    known += (i ? ", " : "") + std::string(toString(View(i)));
  throw Error("unknown view '" + name + "' (known: " + known + ")");
}

void addLightingOptions(CLI::App* cmd, LightingArgs& l, bool temporal) {
  cmd->add_option("--tile-size", l.tileSize, "light culling tile size: 8, 16 or 32");
  cmd->add_option("--tile-capacity", l.tileCapacity, "lights per tile list (overflow is counted)");
  cmd->add_option("--exposure", l.exposure, "linear exposure before the tonemap curve");
  cmd->add_flag("--no-ssao", l.noSsao, "switch SSAO off (the AO input is 1)");
  cmd->add_flag("--no-ssr", l.noSsr, "switch screen-space reflections off");
  cmd->add_option("--ssr-fallback", l.ssrFallback,
                  "where SSR finds nothing on screen: none (fade out), sky (the ambient "
                  "environment in the ray's direction) or probe (six views of the scene rendered "
                  "once from the first frame's camera or --ssr-probe; docs/ssr.md)");
  cmd->add_option("--ssr-probe", l.ssrProbe,
                  "where the SSR probe is rendered from: camera (the first frame's, default), "
                  "centre (of the drawn bounds) or X,Y,Z");
  cmd->add_option("--ssr-probe-size", l.ssrProbeSize,
                  "texels per side of each of the SSR probe's six faces (8..1024, default 128)");
  cmd->add_option("--depth-layers", l.depthLayers,
                  "1 or 2: a second depth layer (the nearest back faces) gives SSAO and SSR "
                  "each surface's thickness (docs/ssao.md, docs/ssr.md)");
  cmd->add_flag("--ssr-diffuse-only", l.ssrDiffuseOnly,
                "reflect only the diffuse (view-independent) part of the lit colour");
  cmd->add_flag("--no-ssr-compact", l.noSsrCompact,
                "SSR: trace from every pixel's invocation instead of a list of the pixels below "
                "the roughness cutoff (the same hits; for comparing their cost)");
  cmd->add_flag("--no-tile-classes", l.noTileClasses,
                "tiled shading: run the light loop in every tile instead of shading the tiles "
                "that list no light without it (the same image; for comparing their cost)");
  cmd->add_flag("--ssr-full-res-pyramid", l.ssrFullResPyramid,
                "SSR Hi-Z: one fetch per iteration from a full-resolution copy of the depth in "
                "the pyramid's closest chain, instead of the depth buffer at level 0 (the same "
                "hits, more memory; docs/ssr.md)");
  cmd->add_option_function<float>(
      "--ao-radius", [&l](const float& v) { l.aoRadius = v; },
      "SSAO radius and range check in world units (> 0; default: 0.5 x the scene's bounds "
      "diagonal / 30)");
  cmd->add_option_function<float>(
      "--ssr-thickness", [&l](const float& v) { l.ssrThickness = v; },
      "SSR: how far behind a surface a ray still hits it, world units (> 0; default: 0.15 x "
      "the scene's bounds diagonal / 30)");
  cmd->add_option("--ssao-resolution", l.ssaoResolution,
                  "full, or half (SSAO on the half-size depth, depth-aware upsample)");
  cmd->add_option("--guard-band", l.guardBands,
                  "pixels of margin rendered around the view for SSAO and SSR to read past its "
                  "border (0: off; not with --temporal; docs/ssao.md, \"Guard band\"); the "
                  "bench takes a list, e.g. 0,32,64")
      ->delimiter(',');
  cmd->add_option_function<uint32_t>(
      "--ssao-rays", [&l](const uint32_t& v) { l.ssaoRays = v; },
      "SSAO directions per pixel, 1..64 (default: the preset's)");
  cmd->add_option_function<uint32_t>(
      "--ssao-steps", [&l](const uint32_t& v) { l.ssaoSteps = v; },
      "SSAO steps per direction, 1..32 (default: the preset's)");
  cmd->add_flag("--no-ssao-blur", l.noSsaoBlur, "raw SSAO, no bilateral blur");
  cmd->add_flag("--no-ssao-noise", l.noSsaoNoise, "the same SSAO directions at every pixel");
  cmd->add_flag("--shadows", l.shadows,
                "shadow maps: cascades for the brightest directional light, one map per "
                "shadowed spot light (docs/shadows.md)");
  cmd->add_option_function<uint32_t>(
      "--shadow-size", [&l](const uint32_t& v) { l.shadowSize = v; },
      "texels per side of each shadow map, a power of two 64..4096 (default: the preset's)");
  cmd->add_option_function<uint32_t>(
      "--shadow-cascades", [&l](const uint32_t& v) { l.shadowCascades = v; },
      "cascades of the directional light's shadow, 1..4 (default: the preset's)");
  cmd->add_option_function<uint32_t>(
      "--shadow-pcf", [&l](const uint32_t& v) { l.shadowPcf = v; },
      "PCF filter width in texels, 1..7 (default: the preset's)");
  cmd->add_option_function<uint32_t>(
      "--shadow-lights", [&l](const uint32_t& v) { l.shadowLights = v; },
      "spot lights with a shadow map, the most important to the view, 0..4 (default 1)");
  cmd->add_option("--contact-steps", l.contactSteps,
                  "screen-space contact shadows for the lights with maps: steps, 0..32 (0: off)");
  cmd->add_option("--refraction-levels", l.refractionLevels,
                  "transmission: blur levels of the refracted image, 1..12 (0: glass drawn "
                  "opaque, as its base layer; default 7)");
  cmd->add_option("--gbuffer", l.gbuffer, "G-buffer layout: compact (16 B/px) or high (28 B/px)");
  if (temporal)
    cmd->add_option("--temporal", l.temporal,
                    "accumulate over frames: off, ao, ssr, ao,ssr or on (docs/temporal.md)");
  cmd->add_option("--history", l.history, "temporal: frames a pixel's history averages at most (1..256)");
  cmd->add_flag("--ao-after-blur", l.aoAfterBlur,
                "temporal AO: accumulate the blurred AO (default: the raw AO, then the blur)");
  cmd->add_option("--blur-shrink-age", l.shrinkAge,
                  "temporal AO before the blur: history age at which the blur stops (0: never)");
  cmd->add_flag("--no-ao-blur-tiles", l.noAoBlurTiles,
                "temporal AO before the blur: blur every pixel (default: only the 8x8 tiles "
                "holding a pixel younger than the shrink age; the same AO)");
  cmd->add_flag("--no-fused-resolve", l.noFusedResolve,
                "temporal AO: resolve in a pass of its own (default: in the SSAO pass, at full "
                "resolution with one depth layer; the same AO)");
  cmd->add_flag("--no-ssr-clamp", l.noSsrClamp,
                "temporal SSR: no neighbourhood clamp of the history colour");
  cmd->add_option("--velocity", l.velocity,
                  "temporal motion: auto, target (G-buffer motion vectors) or depth (rebuilt from "
                  "depth and the previous camera)");
  cmd->add_option("--culling", l.culling,
                  "tiled light culling: bounds (each tile's depth range), mask (its 32-bin depth "
                  "mask, Harada 2012) or boxes (the mask and each bin's surface bounds); the "
                  "bench takes a list, e.g. bounds,mask,boxes")
      ->delimiter(',');
  cmd->add_option("--specular-aa", l.specularAa,
                  "specular anti-aliasing: toksvig (roughness widened where the normal map's mips "
                  "spread), geometric (where the normal changes across a pixel), "
                  "toksvig+geometric, or off");
  cmd->add_option("--coverage-mips", l.coverageMips,
                  "coverage-preserving alpha mips for alpha-tested textures: on or off");
  cmd->add_flag("--mip0-only", l.mip0Only,
                "debug: sample every texture at mip 0 only (render at k x the size and "
                "box-filter down: the minification reference, docs/gltf.md)");
}

DeviceLimits anyDeviceLimits() {
  DeviceLimits l;
  l.maxImageDimension2D = ~0u;
  l.maxStorageBufferRange = ~0ull;
  l.maxComputeWorkGroupCount[0] = l.maxComputeWorkGroupCount[1] = ~0u;
  l.maxColorAttachments = 8;
  l.maxTexelBufferElements = ~0u;
  return l;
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
  CLI::Option* demo = cmd->add_option("--demo", a.demo, "built-in procedural scene (courtyard, crowd, glass, lights)");
  CLI::Option* scene = cmd->add_option("--scene", a.scene, "glTF 2.0 file (.gltf or .glb)");
  demo->excludes(scene);
  if (lights) {
    cmd->add_option("--lights", a.lights, "coloured point lights in the demo scene (0..65536)")
        ->excludes(scene);
  }
  cmd->add_option("--camera", a.camera, "scene camera index");
  cmd->add_option("--time", a.time,
                  "pose the scene's glTF animation at this time, seconds (held before the first "
                  "and after the last key)");
  cmd->add_option("--animation", a.animation, "which glTF animation --time poses (default 0)");
  cmd->add_option("--scene-scale", a.scale,
                  "scale the scene, its lights and cameras by this factor (1e-6..1e6): the same "
                  "picture in other units");
  cmd->add_option("--allow-path", a.allowPaths,
                  "a folder besides the model's own that its URIs may read (repeatable)")
      ->needs(scene);
  std::string names;
  for (std::string_view n : budgetNames()) names += (names.empty() ? "" : ", ") + std::string(n);
  cmd->add_option("--budget", a.budget,
                  "raise or lower one load limit, NAME=COUNT (K, M, G suffixes; repeatable); "
                  "names: " +
                      names + " (docs/robustness.md)")
      ->needs(scene);
}

std::string statsJson(const Context& ctx, const Settings& s, const std::string& preset,
                      const Frame& f) {
  JsonWriter j;
  j.beginObject();
  j.value("device", ctx.deviceName()).value("driver", ctx.driverInfo());
  j.value("host_heap_kept", ctx.hostHeapKept());
  j.value("width", s.width).value("height", s.height);
  j.value("preset", preset).value("mode", toString(s.mode));
  if (s.mode == LightingMode::Tiled) j.value("culling", toString(s.culling));
  j.beginArray("passes_planned");
  for (const std::string& p : f.stats.plannedPasses) j.value("", p);
  j.endArray();
  j.beginArray("passes_culled");
  for (const std::string& p : f.stats.culledPasses) j.value("", p);
  j.endArray();
  j.beginObject("passes");
  for (const PassTiming& t : f.stats.passes) j.beginObject(t.name).value("ms", t.ms).endObject();
  j.endObject();
  j.value("frame_ms", f.stats.frameMs);
  j.value("bytes_allocated", f.stats.bytesAllocated);
  j.value("transient_bytes_unaliased", f.stats.transientBytesUnaliased);
  j.value("transient_bytes_aliased", f.stats.transientBytesAliased);
  j.value("readback_bytes", f.stats.readbackBytes);
  j.value("guard_band_bytes", f.stats.guardBandBytes);
  j.value("guard_band_bytes_aliased", f.stats.guardBandBytesAliased);
  j.beginObject("resources");
  for (const ResourceBytes& r : f.stats.resources) {
    j.beginObject(r.name).value("bytes", r.bytes);
    if (r.arena >= 0) j.value("arena", uint64_t(r.arena)).value("offset", r.offset);
    if (r.persistent) j.value("persistent", true);
    j.endObject();
  }
  j.endObject();
  j.value("scene_bytes", f.stats.sceneBytes);
  j.value("triangles", f.stats.triangles);
  j.value("draws_skipped", f.stats.drawsSkipped);
  j.beginObject("counters");
  for (const auto& [name, v] : f.stats.counters) j.value(name, v);
  j.endObject();
  j.beginArray("aovs");
  for (const auto& [aov, img] : f.aovs) j.value("", toString(aov));
  j.endArray();
  // Which lights got shadow maps (scene indices), and the cascades' far view distances.
  j.beginArray("shadowed_lights");
  for (uint32_t l : f.stats.shadowedLights) j.value("", l);
  j.endArray();
  j.beginArray("shadow_cascade_splits");
  for (float t : f.stats.shadowCascadeSplits) j.value("", double(t));
  j.endArray();
  j.beginArray("notes");
  for (const std::string& n : f.stats.notes) j.value("", n);
  j.endArray();
  j.endObject();
  return j.str();
}

}  // namespace gloam::cli
