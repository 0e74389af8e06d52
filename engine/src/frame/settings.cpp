#include "gloam/settings.hpp"

#include <cmath>
#include <array>
#include <string>

#include "gloam/error.hpp"
#include "shared/gpu_types.h"

namespace gloam {

namespace {
constexpr std::array<std::string_view, size_t(Aov::Count)> kAovNames = {
    "beauty", "albedo",     "normal", "depth",    "roughness", "metallic", "ao",
    "ao_raw", "reflection", "lights", "emissive", "velocity",  "history",  "shadow"};
constexpr std::array<std::string_view, size_t(View::Count)> kViewNames = {
    "beauty",   "albedo",   "normal",  "depth",      "roughness",
    "metallic", "ao",       "ao_raw",  "reflection", "reflection_weight",
    "lights",   "emissive", "history", "cascades",   "shadow_map", "depth_back",
    "fallback_weight"};
constexpr std::array<std::string_view, 4> kPresetNames = {"fast", "balanced", "quality",
                                                          "reference"};
constexpr std::array<std::string_view, 4> kModeNames = {"forward", "deferred", "tiled",
                                                       "volumes"};
constexpr std::array<std::string_view, 3> kVelocityNames = {"auto", "target", "depth"};
}  // namespace

std::string_view toString(VelocitySource v) {
  return kVelocityNames.at(size_t(v));
}
std::optional<VelocitySource> parseVelocitySource(std::string_view name) {
  for (size_t i = 0; i < kVelocityNames.size(); ++i)
    if (kVelocityNames[i] == name) return VelocitySource(i);
  return std::nullopt;
}

std::string_view toString(Aov aov) {
  return kAovNames.at(size_t(aov));
}
std::optional<Aov> parseAov(std::string_view name) {
  for (size_t i = 0; i < kAovNames.size(); ++i)
    if (kAovNames[i] == name) return Aov(i);
  return std::nullopt;
}
std::string_view toString(View v) {
  return kViewNames.at(size_t(v));
}
std::optional<View> parseView(std::string_view name) {
  for (size_t i = 0; i < kViewNames.size(); ++i)
    if (kViewNames[i] == name) return View(i);
  if (name == "shadow-map") return View::ShadowMap;
  return std::nullopt;
}
Aov sourceAov(View v) {
  switch (v) {
    case View::Beauty:
      return Aov::Beauty;
    case View::Albedo:
    case View::Cascades:
      return Aov::Albedo;
    case View::ShadowMap:
      return Aov::Shadow;
    case View::Normal:
      return Aov::Normal;
    case View::Depth:
    case View::DepthBack:  // the second layer's producer is checked by planFrame
      return Aov::Depth;
    case View::Roughness:
      return Aov::Roughness;
    case View::Metallic:
      return Aov::Metallic;
    case View::Ao:
      return Aov::Ao;
    case View::AoRaw:
      return Aov::AoRaw;
    case View::Reflection:
    case View::ReflectionWeight:
    case View::FallbackWeight:  // the fallback is checked by planFrame
      return Aov::Reflection;
    case View::Lights:
      return Aov::Lights;
    case View::History:
      return Aov::History;
    case View::Emissive:
    case View::Count:
      break;
  }
  return Aov::Emissive;
}
std::string_view toString(Preset p) {
  return kPresetNames.at(size_t(p));
}
std::optional<Preset> parsePreset(std::string_view name) {
  for (size_t i = 0; i < kPresetNames.size(); ++i)
    if (kPresetNames[i] == name) return Preset(i);
  return std::nullopt;
}
std::string_view toString(LightingMode m) {
  return kModeNames.at(size_t(m));
}
std::optional<LightingMode> parseLightingMode(std::string_view name) {
  for (size_t i = 0; i < kModeNames.size(); ++i)
    if (kModeNames[i] == name) return LightingMode(i);
  return std::nullopt;
}

std::string_view toString(SsaoResolution r) {
  return r == SsaoResolution::Half ? "half" : "full";
}
std::optional<SsaoResolution> parseSsaoResolution(std::string_view name) {
  if (name == "full") return SsaoResolution::Full;
  if (name == "half") return SsaoResolution::Half;
  return std::nullopt;
}
std::string_view toString(SsrFallback f) {
  return f == SsrFallback::Sky ? "sky" : f == SsrFallback::Probe ? "probe" : "none";
}
std::optional<SsrFallback> parseSsrFallback(std::string_view name) {
  if (name == "none") return SsrFallback::None;
  if (name == "sky") return SsrFallback::Sky;
  if (name == "probe") return SsrFallback::Probe;
  return std::nullopt;
}
std::string_view toString(SpecularAa s) {
  switch (s) {
    case SpecularAa::Toksvig: return "toksvig";
    case SpecularAa::Geometric: return "geometric";
    case SpecularAa::ToksvigGeometric: return "toksvig+geometric";
    case SpecularAa::Off: break;
  }
  return "off";
}
std::optional<SpecularAa> parseSpecularAa(std::string_view name) {
  for (SpecularAa s : {SpecularAa::Off, SpecularAa::Toksvig, SpecularAa::Geometric,
                       SpecularAa::ToksvigGeometric})
    if (name == toString(s)) return s;
  return std::nullopt;
}
std::string_view toString(CullingMode m) {
  switch (m) {
    case CullingMode::Mask: return "mask";
    case CullingMode::Boxes: return "boxes";
    case CullingMode::Bounds: break;
  }
  return "bounds";
}
std::optional<CullingMode> parseCullingMode(std::string_view name) {
  for (CullingMode m : {CullingMode::Bounds, CullingMode::Mask, CullingMode::Boxes})
    if (name == toString(m)) return m;
  return std::nullopt;
}
std::string_view toString(GBufferPrecision p) {
  return p == GBufferPrecision::High ? "high" : "compact";
}
std::optional<GBufferPrecision> parseGBufferPrecision(std::string_view name) {
  if (name == "compact") return GBufferPrecision::Compact;
  if (name == "high") return GBufferPrecision::High;
  return std::nullopt;
}

AovSet AovSet::all() {
  AovSet s;
  for (uint32_t i = 0; i < uint32_t(Aov::Count); ++i) s.add(Aov(i));
  s.bits |= kAllAvailable;
  return s;
}

AovSet AovSet::of(std::initializer_list<Aov> aovs) {
  AovSet s;
  for (Aov a : aovs) s.add(a);
  return s;
}

std::vector<Aov> AovSet::list() const {
  std::vector<Aov> out;
  for (uint32_t i = 0; i < uint32_t(Aov::Count); ++i)
    if (has(Aov(i))) out.push_back(Aov(i));
  return out;
}

AovSet parseAovList(std::string_view list) {
  AovSet set = AovSet::of({Aov::Beauty});
  size_t start = 0;
  while (start <= list.size()) {
    size_t comma = list.find(',', start);
    std::string_view item = list.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    if (item == "all") {
      set.bits |= AovSet::all().bits;
    } else if (!item.empty()) {
      auto aov = parseAov(item);
      if (!aov) {
        std::string known;
        for (std::string_view n : kAovNames) known += (known.empty() ? "" : ", ") + std::string(n);
        throw Error("unknown AOV '" + std::string(item) + "' (known: " + known + ", all)");
      }
      set.add(*aov);
    }
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return set;
}

Settings presetSettings(Preset p, uint32_t width, uint32_t height) {
  Settings s;
  s.width = width;
  s.height = height;
  applyPreset(s, p);
  return s;
}

void applyPreset(Settings& s, Preset p) {
  SsaoSettings& a = s.ssao;
  // Chosen from the Pareto front of `gloam bench --sweep bench/atlas.json` (docs/tradeoffs.md):
  // among full-resolution, noise-rotated, blurred settings (without the noise and the blur the
  // error turns into visible streaks that the MAE under-weights), fast is the cheapest point
  // on the courtyard's front, balanced the knee, and quality 4 rays x 6 steps, which beat
  // 8 x 3 (the old quality) on every atlas scene in both cost and error. `reference` is the
  // best screen space can do: many rays and steps, the same directions everywhere, no blur.
  switch (p) {
    case Preset::Fast:
      a.rays = 2, a.steps = 2, a.noise = a.blur = true, a.blurNormals = false;
      break;
    case Preset::Balanced:
      a.rays = 4, a.steps = 3, a.noise = a.blur = a.blurNormals = true;
      break;
    case Preset::Quality:
      a.rays = 4, a.steps = 6, a.noise = a.blur = a.blurNormals = true;
      break;
    case Preset::Reference:
      a.rays = 64, a.steps = 16, a.noise = a.blur = false;
      break;
  }
  // Translucent surfaces: lights per blended draw. On the courtyard 8 lights leave 3.7 %
  // relative error against all lights and 16 leave 0.27 % for +0.1-0.2 ms of a pass that is
  // under 1 % of the frame: quality takes 16; `reference` all of them.
  s.translucentLights = p == Preset::Quality ? 16u : p == Preset::Reference ? 1024u : 8u;
  // Shadows (when enabled): map size, cascades and PCF width per preset, from the courtyard
  // sweep against ray-traced visibility (docs/shadows.md, "Presets"): PCF 1 beats every
  // wider box at every map size (these lights are punctual), cascades beyond 2-3 bought
  // nothing there, and the map size is what pays.
  ShadowSettings& sh = s.shadows;
  switch (p) {
    case Preset::Fast:
      sh.mapSize = 512, sh.cascades = 2, sh.pcf = 1;
      break;
    case Preset::Balanced:
      sh.mapSize = 1024, sh.cascades = 2, sh.pcf = 1;
      break;
    case Preset::Quality:
      sh.mapSize = 2048, sh.cascades = 3, sh.pcf = 1;
      break;
    case Preset::Reference:
      sh.mapSize = 4096, sh.cascades = 4, sh.pcf = 1;
      break;
  }
  // SSR: the preset sets the Hi-Z iteration cap and the linear march's step count; the
  // mode (Hi-Z or linear) is a separate choice. `reference` with the linear march takes
  // 256 steps of at most one pixel: the accuracy baseline.
  SsrSettings& r = s.ssr;
  switch (p) {
    case Preset::Fast:
      r.maxIterations = 32, r.steps = 16;
      break;
    case Preset::Balanced:
      r.maxIterations = 64, r.steps = 32;
      break;
    case Preset::Quality:
      r.maxIterations = 128, r.steps = 64;
      break;
    case Preset::Reference:
      r.maxIterations = 256, r.steps = 256;
      break;
  }
}

void scaleToScene(Settings& s, float sceneSize) {
  // Shadow biases are in texels and the distance scene-derived; contact shadows are not.
  s.shadows.contactLength *= sceneSize / kReferenceSceneSize;
  s.shadows.contactThickness *= sceneSize / kReferenceSceneSize;
  if (!(sceneSize > 0.0f) || !(sceneSize < 1e30f)) return;
  // Scene bounds rather than per-pixel view depth: AO and its ray-traced reference need one
  // radius in world units, and a bound fixed per scene keeps every camera and frame alike.
  const float k = sceneSize / kReferenceSceneSize;
  s.ssao.radius *= k;
  s.ssao.range *= k;
  s.ssr.thickness *= k;
  s.ssr.maxDistance *= k;
}

void validate(const Settings& s, uint32_t maxDimension) {
  if (uint32_t(s.view) >= uint32_t(View::Count))
    throw Error("view " + std::to_string(uint32_t(s.view)) + " is not a known debug view");
  if (s.width == 0 || s.height == 0)
    throw Error("image size " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                " is invalid: width and height must be at least 1");
  // The enlarged extent must fit the device too (64-bit: an absurd band must not wrap).
  if (s.guardBand > 0 &&
      (uint64_t(s.width) + 2ull * s.guardBand > maxDimension ||
       uint64_t(s.height) + 2ull * s.guardBand > maxDimension))
    throw Error("guard band " + std::to_string(s.guardBand) + " px around " +
                std::to_string(s.width) + "x" + std::to_string(s.height) + " needs " +
                std::to_string(uint64_t(s.width) + 2ull * s.guardBand) + "x" +
                std::to_string(uint64_t(s.height) + 2ull * s.guardBand) +
                ", over the maximum " + std::to_string(maxDimension) +
                " per side: use a smaller band");
  if (s.width > maxDimension || s.height > maxDimension)
    throw Error("image size " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                " exceeds the maximum " + std::to_string(maxDimension) + " per side");
  if (s.depthLayers < 1 || s.depthLayers > 2)
    throw Error("depth layers " + std::to_string(s.depthLayers) +
                " is not supported (1: the G-buffer's depth, 2: also the nearest back faces)");
  const SsrSettings& r = s.ssr;
  if (r.maxIterations < 1 || r.maxIterations > 4096 || r.steps < 1 || r.steps > 4096 ||
      r.recover > 64)
    throw Error("SSR iterations and steps must be 1..4096 and recovery 0..64");
  if (!(r.maxDistance > 0.0f && r.maxDistance < 1e30f) ||
      !(r.thickness > 0.0f && r.thickness < 1e30f) ||
      !(r.roughnessCutoff >= 0.0f && r.roughnessCutoff <= 1.0f))
    throw Error(
        "SSR max distance and thickness must be positive and finite, the roughness "
        "cutoff in [0, 1]");
  if (uint32_t(r.fallback) > uint32_t(SsrFallback::Probe))
    throw Error("SSR fallback " + std::to_string(uint32_t(r.fallback)) +
                " is not one of none, sky, probe");
  if (r.probeSize < 8 || r.probeSize > 1024)
    throw Error("SSR probe size must be 8..1024 texels per face (got " +
                std::to_string(r.probeSize) + ")");
  if (uint32_t(r.probeAt) > uint32_t(ProbeAt::Position))
    throw Error("SSR probe placement " + std::to_string(uint32_t(r.probeAt)) +
                " is not one of camera, centre, position");
  for (float c : r.probePosition)
    if (!(std::abs(c) < 1e30f)) throw Error("SSR probe position must be finite");
  const SsaoSettings& a = s.ssao;
  if (a.rays < 1 || a.rays > 64 || a.steps < 1 || a.steps > 32)
    throw Error("SSAO rays must be 1..64 and steps 1..32 (got " + std::to_string(a.rays) + " x " +
                std::to_string(a.steps) + ")");
  if (a.resolution == SsaoResolution::Half && !a.blur)
    throw Error("SSAO at half resolution needs the blur: it is the depth-aware upsample");
  if (!(a.radius >= 0.0f && a.radius < 1e30f) || !(a.range >= 0.0f && a.range < 1e30f) ||
      !(a.bias >= 0.0f && a.bias < 1.0f))
    throw Error("SSAO radius and range must be finite and >= 0, bias in [0, 1)");
  const TemporalSettings& t = s.temporal;
  if (t.maxHistory < 1 || t.maxHistory > 256)
    throw Error("temporal history length must be 1..256 frames (got " +
                std::to_string(t.maxHistory) + ")");
  if (!(t.depthTolerance > 0.0f && t.depthTolerance < 1e30f) ||
      !(t.normalTolerance >= -1.0f && t.normalTolerance <= 1.0f))
    throw Error("temporal depth tolerance must be > 0 and finite, the normal tolerance in [-1, 1]");
  if (t.shrinkAge > 256)
    throw Error("temporal blur shrink age must be 0..256 frames (got " +
                std::to_string(t.shrinkAge) + ")");
  if (uint32_t(t.velocity) > uint32_t(VelocitySource::Depth))
    throw Error("temporal velocity source " + std::to_string(uint32_t(t.velocity)) +
                " is not known");
  const ShadowSettings& sh = s.shadows;
  if (sh.mapSize < 64 || sh.mapSize > 4096 || (sh.mapSize & (sh.mapSize - 1)) != 0)
    throw Error("shadow map size " + std::to_string(sh.mapSize) +
                " must be a power of two in 64..4096");
  if (sh.cascades < 1 || sh.cascades > 4)
    throw Error("shadow cascades " + std::to_string(sh.cascades) + " must be 1..4");
  if (sh.pcf < 1 || sh.pcf > 7)
    throw Error("shadow PCF width " + std::to_string(sh.pcf) + " must be 1..7 texels");
  if (sh.localLights > GLOAM_MAX_SHADOWED_LOCAL)
    throw Error("shadowed spot lights " + std::to_string(sh.localLights) + " must be 0.." +
                std::to_string(GLOAM_MAX_SHADOWED_LOCAL));
  if (!(sh.normalBias >= 0.0f && sh.normalBias <= 64.0f) ||
      !(sh.slopeBias >= 0.0f && sh.slopeBias <= 64.0f))
    throw Error("shadow normal and slope biases must be in [0, 64] texels");
  if (sh.contactSteps > 32 || !(sh.contactLength > 0.0f && sh.contactLength < 1e30f) ||
      !(sh.contactThickness > 0.0f && sh.contactThickness < 1e30f))
    throw Error("contact shadows: steps must be 0..32, length and thickness positive and finite");
  if (!(sh.distance >= 0.0f && sh.distance < 1e30f))
    throw Error("shadow distance must be finite and >= 0 (0: the scene's extent)");
}

}  // namespace gloam
