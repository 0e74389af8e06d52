#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gloam {

enum class Preset { Fast, Balanced, Quality, Reference };
// Forward and Deferred evaluate every light at every fragment or pixel (brute-force
// baselines); Volumes is classic deferred shading (each local light's screen bounds drawn
// additively over the G-buffer, docs/benchmarks.md); Tiled culls lights per screen tile.
enum class LightingMode { Forward, Deferred, Tiled, Volumes };

// Named outputs of a frame (EXR layers, DESIGN.md §3).
enum class Aov : uint32_t {
  Beauty,
  Albedo,
  Normal,
  Depth,
  Roughness,
  Metallic,
  Ao,
  AoRaw,
  Reflection,
  Lights,
  Emissive,
  Velocity,  // screen motion to the previous frame (UV units) and previous view depth
  History,   // temporal: frames each pixel's AO and SSR history averages (1: rejected, reset)
  Shadow,    // visibility of the shadowed lights, weighted by their irradiance (docs/shadows.md)
  Count
};

std::string_view toString(Aov aov);
std::optional<Aov> parseAov(std::string_view name);

// What a frame's LDR output shows (Frame::ldrRgba8, and the image Renderer::record() writes):
// the tonemapped beauty, or a visualisation of one AOV computed on the GPU in place of the
// tonemap (docs/viewer.md gives every mapping). The HDR beauty and read-back AOVs are the
// same in every view.
enum class View : uint32_t {
  Beauty,
  Albedo,            // sRGB-coded base colour as stored
  Normal,            // world normal * 0.5 + 0.5, sky black
  Depth,             // linear depth on a log scale, near white, sky black
  Roughness,         // grey
  Metallic,          // grey
  Ao,                // grey, the AO shading uses (blurred when the blur runs)
  AoRaw,             // grey, before the blur
  Reflection,        // reflected colour, tonemapped like the beauty
  ReflectionWeight,  // grey
  Lights,            // lights per tile as a heat-map ramp; full lists magenta on overflow
  Emissive,          // emissive colour, tonemapped like the beauty
  History,           // temporal: history age per pixel, heat ramp of age / maxHistory (1: rejected)
  Cascades,          // the directional light's shadow cascade each pixel samples, as a tint
  ShadowMap,         // the shadow atlas's depth, letterboxed (name "shadow_map")
  DepthBack,         // the second depth layer (--depth-layers 2) on the depth view's scale,
                     // blue where it equals the first (double-sided), black where empty
  FallbackWeight,    // grey: the share of each reflection the SSR fallback supplies (1: all
                     // of it, no hit; 0: a hit without a doubt), black where nothing is traced
  Count
};
std::string_view toString(View view);
// Also accepts "shadow-map" for ShadowMap.
std::optional<View> parseView(std::string_view name);
// The AOV a view shows (ReflectionWeight: Reflection; Cascades: Albedo, tinted; ShadowMap:
// Shadow, whose producer the atlas also needs); the plan needs that AOV's producer.
Aov sourceAov(View view);
std::string_view toString(Preset preset);
std::optional<Preset> parsePreset(std::string_view name);
std::string_view toString(LightingMode mode);
std::optional<LightingMode> parseLightingMode(std::string_view name);

// A set of AOVs as a bit mask.
struct AovSet {
  // Set by all() / "all": every AOV this build's passes can produce, without an error for
  // those not implemented yet (an explicit request for one of those is an error).
  static constexpr uint32_t kAllAvailable = 1u << 31;
  uint32_t bits = 0;
  static AovSet all();
  static AovSet of(std::initializer_list<Aov> aovs);
  bool has(Aov a) const { return bits & (1u << static_cast<uint32_t>(a)); }
  void add(Aov a) { bits |= 1u << static_cast<uint32_t>(a); }
  std::vector<Aov> list() const;
  bool operator==(const AovSet&) const = default;
};
// Parses "albedo,normal" or "all"; throws gloam::Error naming an unknown AOV.
AovSet parseAovList(std::string_view list);

// Where SSAO runs: every pixel, or half the pixels each way on the depth pyramid's half-size
// closest depth, upsampled to full size by a depth-aware blur (docs/ssao.md).
enum class SsaoResolution { Full, Half };
std::string_view toString(SsaoResolution r);
std::optional<SsaoResolution> parseSsaoResolution(std::string_view name);

// G-buffer formats (docs/gbuffer.md): the compact 16 B/pixel layout, or a high-precision one
// (16-bit base colour and material, 32-bit float octahedral normal; 28 B/pixel) that shows
// what the compact layout's quantization costs.
enum class GBufferPrecision { Compact, High };
std::string_view toString(GBufferPrecision p);
std::optional<GBufferPrecision> parseGBufferPrecision(std::string_view name);

// Texture minification (docs/gltf.md, "Texture minification"): how the mip chains of normal
// maps and alpha-tested base colour textures are built at upload. Both on by default (the
// measurements behind that choice: docs/gltf.md). Changing these uploads the
// scene again (its textures' mips differ).
// Toksvig: from the normal map's mips (texture detail below a pixel). Geometric: from the
// screen-space derivatives of the shading normal (curvature below a pixel, Tokuyoshi and
// Kaplanyan 2019). ToksvigGeometric: both. Toksvig is the default (docs/gltf.md: the
// measurements, and why both is not the default yet).
enum class SpecularAa { Off, Toksvig, Geometric, ToksvigGeometric };
std::string_view toString(SpecularAa s);
std::optional<SpecularAa> parseSpecularAa(std::string_view name);  // off, toksvig, geometric, toksvig+geometric
constexpr bool usesToksvig(SpecularAa s) {
  return s == SpecularAa::Toksvig || s == SpecularAa::ToksvigGeometric;
}
constexpr bool usesGeometricAa(SpecularAa s) {
  return s == SpecularAa::Geometric || s == SpecularAa::ToksvigGeometric;
}
struct TextureSettings {
  // Toksvig: each normal map mip stores its mean normal's length, and the G-buffer (and the
  // forward and translucent passes) widen roughness where it shortens (Toksvig 2005).
  SpecularAa specularAa = SpecularAa::Toksvig;
  // MASK base colour textures get coverage-preserving alpha mips (Castano 2010).
  bool coverageMips = true;
  // Debug, the minification reference: every texture sampled at mip 0 only (render at k x
  // the size and box-filter down; gloam bench --reference).
  bool mip0Only = false;
  bool operator==(const TextureSettings&) const = default;
};

// Screen-space ambient occlusion (docs/ssao.md). rays/steps/noise/blur come from the preset
// (applyPreset); radius and range are in world units.
struct SsaoSettings {
  bool enabled = true;
  uint32_t rays = 4;        // 1..64 directions per pixel
  uint32_t steps = 3;       // 1..32 marching steps per direction
  bool noise = true;        // rotate directions per pixel with the 4x4 noise tile
  bool blur = true;         // bilateral 4x4 blur (off: the final AO is the raw AO)
  bool blurNormals = true;  // the blur also weighs normal similarity (not just depth)
  bool rangeCheck = true;   // test-only switch: occluders far in front are ignored
  float radius = 0.5f;      // world units
  float range = 0.5f;       // world units: nearer occluders than this in front are ignored
  float bias = 0.02f;       // x radius: depth tolerance against self-occlusion
  SsaoResolution resolution = SsaoResolution::Full;
  bool operator==(const SsaoSettings&) const = default;
};

// What SSR reflects where the screen has no answer (SsrSettings::fallback).
enum class SsrFallback { None, Sky, Probe };
// Where the SSR probe stands: at the camera of the frame that first renders it (it sees what
// the camera sees and what lies outside the view, not what the camera's view hides), at the
// centre of the drawn bounds (it may see behind occluders, or stand inside an object), or at
// SsrSettings::probePosition (docs/ssr.md, "The probe fallback").
enum class ProbeAt { Camera, Centre, Position };
std::string_view toString(SsrFallback f);
std::optional<SsrFallback> parseSsrFallback(std::string_view name);  // none, sky, probe

// Screen-space reflections (docs/ssr.md). Mode, iterations and steps come from the preset.
struct SsrSettings {
  bool enabled = true;
  bool hiz = true;               // Hi-Z traversal; false: the linear-march baseline
  uint32_t maxIterations = 64;   // Hi-Z iteration cap per ray
  uint32_t steps = 32;           // linear march: steps per ray (256: at most 1 px each)
  uint32_t recover = 0;          // occluders a ray may pass before it gives up
  float maxDistance = 8.0f;      // world units
  float thickness = 0.15f;       // world units: how far behind a surface still counts as a hit
  float roughnessCutoff = 0.5f;  // rougher surfaces get no reflection
  // Reflect only the view-independent part of the lit colour (emissive, diffuse light and
  // ambient): the specular part at the hit was shaded for the camera's view direction, not
  // the reflected ray's (docs/ssr.md). Costs one RGBA16F image written by shading.
  bool diffuseOnly = false;
  // Where a ray finds nothing on screen (it leaves the image, stops at an occluder or misses),
  // blended in by how little the screen-space hit is trusted (docs/ssr.md, "What the screen
  // lacks"): nothing (the reflection fades out), the sky (the hemispherical ambient looked up
  // in the ray's direction), or a probe: six 90-degree views of the lit scene with their
  // distances, rendered once from where probeAt puts it, which the ray marches (distance
  // impostors, Szirmay-Kalos et al. 2005); where the probe sees nothing the ray meets, the
  // sky.
  SsrFallback fallback = SsrFallback::None;
  uint32_t probeSize = 128;       // texels per side of each of the probe's six faces (8..1024)
  ProbeAt probeAt = ProbeAt::Camera;            // where the probe stands
  float probePosition[3] = {0.0f, 0.0f, 0.0f};  // world position for ProbeAt::Position
  bool readHits = false;  // read back each ray's hit pixel and iterations (bench, tests)
  // Trace only the pixels below the roughness cutoff: a classification pass lists them and the
  // trace runs over the list in full work groups (an indirect dispatch, as FidelityFX SSSR
  // does), instead of every pixel's invocation testing its roughness (docs/ssr.md). The same
  // hits either way; off is the per-pixel dispatch, kept for the benchmark's comparison.
  bool compact = true;
  // The Hi-Z march reads one image at every level: the closest chain gets a full-resolution
  // mip 0, a copy of the depth buffer written by the pyramid's first dispatch (4 B per pixel
  // of the power-of-two base, FramePlan::pyramidFullRes). Off: level 0 is the depth buffer
  // itself, so a row whose lanes sit at different levels runs both fetches. The same hits
  // either way. Off by default: on lavapipe the march gains 3.5 % and the pyramid's copy
  // costs about as much, for 14 % more frame memory at 1280x720 (docs/ssr.md, "One fetch per
  // iteration"); a GPU, where a divergent row pays for both fetches' latency, may differ.
  bool fullResPyramid = false;
  bool operator==(const SsrSettings&) const = default;
};

// Where the temporal passes get each pixel's motion from (docs/temporal.md): a velocity target
// the G-buffer pass writes from current and previous camera and per-draw transforms (right
// for moving draws), or the depth buffer and the previous camera alone (static geometry only:
// a moving draw's pixels then reproject as if it stood still). Auto: the target when the
// scene has a moving draw, depth otherwise.
enum class VelocitySource { Auto, Target, Depth };
std::string_view toString(VelocitySource v);
std::optional<VelocitySource> parseVelocitySource(std::string_view name);

// Temporal accumulation of SSAO and SSR over frames (docs/temporal.md). Off, every frame
// stands alone and samples the same directions. On, the sampling sequence advances per frame
// and each pixel blends its reprojected history with the new frame (exponential blend of at
// most maxHistory frames); history is rejected where the reprojected surface's depth or
// normal differ, and reset on a camera cut (Renderer::resetHistory), a resize or a change of
// any other setting.
struct TemporalSettings {
  bool ao = false;              // accumulate AO (the AO shading reads)
  bool ssr = false;             // accumulate reflections (colour and weight)
  // 1..256: the blend weight of a new frame is >= 1/maxHistory. 32: 16 left the static
  // camera's shimmer at 3.0-3.4x below the jittered frames', 32 takes it to 4.4-4.9x with the
  // same disocclusion recovery and orbit error (docs/temporal.md, "History length").
  uint32_t maxHistory = 32;
  bool clampSsr = true;         // clamp SSR history to the new frame's 3x3 colour range
  // AO accumulates the raw AO, and the bilateral blur then runs over the accumulation with
  // a footprint that shrinks as history grows (none from shrinkAge frames on; 0: the full
  // blur always). false: the blurred AO accumulates. Full resolution only (half-resolution AO
  // accumulates after its upsampling blur). Chosen by measurement: docs/temporal.md.
  bool aoBeforeBlur = true;
  uint32_t shrinkAge = 8;
  // With aoBeforeBlur and shrinkAge > 1: the resolve writes the blur's output where the
  // footprint is none (the pixel's own AO) and the blur runs only over the 8x8 tiles holding a
  // younger pixel (an indirect dispatch); the AO is the same bit for bit. false: the blur runs
  // over every pixel (for comparison: docs/temporal.md, "Blurring only what is young").
  bool blurTiles = true;
  // With blurTiles, full-resolution AO and one depth layer: the AO pass runs the resolve at
  // each pixel it has just traced (one pass, which reuses the pixel's depth, normal and
  // position and stores the raw AO only for the ao_raw AOV or view); the same AO up to the raw
  // AO's half-float rounding. false: a resolve pass of its own (for comparison:
  // docs/temporal.md, "Fusing the resolve into the SSAO pass").
  bool fusedResolve = true;
  float depthTolerance = 0.02f; // relative view-depth difference that rejects history
  float normalTolerance = 0.9f; // cosine between normals below which history is rejected
  VelocitySource velocity = VelocitySource::Auto;
  bool operator==(const TemporalSettings&) const = default;
};

// Shadow maps for the lights that need them (docs/shadows.md): cascaded maps for the brightest
// directional light, one perspective map each for the `localLights` spot lights that
// contribute most to the view, all tiles of one depth atlas read by the shading and
// translucent passes. Point lights stay unshadowed (no cube maps yet). Off by default: the
// lighting tests and goldens compare against unshadowed references.
struct ShadowSettings {
  bool enabled = false;
  uint32_t mapSize = 1024;  // texels per side of each map (a power of two, 64..4096)
  uint32_t cascades = 2;    // 1..4 maps for the directional light, split over the view
  uint32_t pcf = 1;         // PCF box filter width in texels (1..7): (pcf + 1)^2 taps
  uint32_t localLights = 1; // K: spot lights with a map (0..4), the most important to the view
  // Receiver offsets in texels of its map, over the PCF footprint's half width: along its
  // normal, and towards the light x tan(angle to the light). Chosen by measurement
  // (tests/gpu/shadow_test.cpp, docs/shadows.md): the smallest that leave no acne from 0 to
  // 85 degrees; a larger normal offset moves grazing outlines (peter-panning).
  float normalBias = 0.25f;
  float slopeBias = 1.0f;
  // How far from the camera cascades reach (world units); 0: the farthest drawn point.
  float distance = 0.0f;
  // Screen-space contact shadows for the lights with maps (the shading pass): a march of
  // `contactSteps` steps (0: off, 1..32) over `contactLength` towards the light through the
  // depth buffer, jittered by the 4x4 noise tile; a step behind the depth buffer by less
  // than `contactThickness` is occluded. World units, scaled by scaleToScene.
  uint32_t contactSteps = 0;
  float contactLength = 0.3f;
  float contactThickness = 0.1f;
  // Read the shadow atlas back into Frame::shadowAtlas (render() only; for tests and tools).
  bool readAtlas = false;
  bool operator==(const ShadowSettings&) const = default;
};

// Tiled light culling (docs/lighting.md, "Tiled culling"): which lights a tile lists.
// Bounds: each light's sphere against the tile's view-space box between its closest and
// farthest depth. Mask: also against the tile's 32-bin depth mask (Harada 2012, "2.5D
// culling"), so a tile whose pixels lie at a few depths drops the lights between them.
// Boxes: also against the view-space bounds of the tile's surface points in each occupied
// bin (Olsson et al. 2012's explicit cluster bounds), so a light above a floor is dropped
// from the floor's tiles. Every mode lists every light that reaches a pixel of the tile; the
// shading pass reads them alike.
enum class CullingMode { Bounds, Mask, Boxes };
std::string_view toString(CullingMode m);
std::optional<CullingMode> parseCullingMode(std::string_view name);  // bounds, mask, boxes

struct Settings {
  uint32_t width = 1280;
  uint32_t height = 720;
  LightingMode mode = LightingMode::Tiled;
  bool hdr32 = false;  // RGBA32F HDR target (the accuracy setting) instead of RGBA16F
  GBufferPrecision gbuffer = GBufferPrecision::Compact;
  // Outputs to read back after the frame. Beauty is always produced.
  AovSet aovs = AovSet::of({Aov::Beauty});
  // What the LDR output shows (see View); planFrame() throws when no pass produces it.
  View view = View::Beauty;

  // Tiled light culling.
  uint32_t tileSize = 16;       // 8, 16 or 32 pixels (a specialization constant)
  uint32_t tileCapacity = 256;  // lights per tile list; more are counted as overflow
  CullingMode culling = CullingMode::Bounds;  // why not mask yet: docs/lighting.md
  // Tiled shading: tiles whose list is empty are shaded by a pipeline without the tile's
  // light loop (FramePlan::shadingTileClasses, docs/lighting.md, "Empty tiles"); off: every
  // pixel runs the loop, as a comparison. The same image either way.
  bool tileClasses = true;
  // Illuminance (scene units) at which a light without a range is cut off.
  float lightCutoff = 0.01f;
  // Hemispherical ambient (multiplied by AO); the sky colour is ambientSky.
  float ambientSky[3] = {0.16f, 0.19f, 0.24f};
  float ambientGround[3] = {0.07f, 0.065f, 0.06f};
  float exposure = 1.0f;  // linear multiplier before the tonemap curve
  // Read back every tile's light list into Frame::tiles (tests, debugging).
  bool readTileLists = false;
  // Depth layers (docs/ssao.md, docs/ssr.md, "Second depth layer"): 1 = the G-buffer's depth
  // only, SSAO and SSR assume a constant thickness behind every surface; 2 = also the depth of
  // the nearest back face behind each pixel's visible surface (a depth-only pass, after Mara
  // et al. 2016's deep G-buffer), so SSAO and SSR know each surface's thickness. Planned only
  // when full-resolution SSAO or SSR runs.
  uint32_t depthLayers = 1;
  SsaoSettings ssao;
  SsrSettings ssr;
  TemporalSettings temporal;
  TextureSettings textures;
  ShadowSettings shadows;
  // TranslucentPass: each blended draw is lit by at most this many lights (the ones that
  // contribute most to its bounds) plus ambient. 0: ambient only.
  uint32_t translucentLights = 8;
  // Transmission (screen-space refraction, docs/transmission.md): levels of the blurred
  // refraction source, 1..12 (level k blurs over ~2^k pixels: rough glass reads the higher
  // ones; 1 keeps only the sharp image). 0 turns refraction off: transmitting surfaces are
  // drawn as their base layer (opaque, still by the translucent pass).
  uint32_t refractionLevels = 7;
  // Guard band (docs/ssao.md, docs/ssr.md, "Guard band"): pixels of margin rendered on each
  // side of the view. The G-buffer, pyramid, culling, SSAO, shading and SSR run over the
  // enlarged (width + 2 M) x (height + 2 M) extent with the projection widened so that the
  // view is its exact centre; every output (images, AOVs, host target) is the W x H crop. SSAO
  // and SSR then find occluders and hits just outside the view. 0: off. Planned only when SSAO
  // or SSR runs and temporal reuse is off (FramePlan::guardBand; a note says why otherwise).
  uint32_t guardBand = 0;
  bool operator==(const Settings&) const = default;
};

// Sets the preset's knobs (SSAO rays, steps, noise, blur; SSR iterations and steps; lights per
// translucent draw). Chosen from measurements: docs/tradeoffs.md. A default Settings holds
// the balanced knobs; a preset is applied to settings, it is not a field of them (one field
// that named a preset while the knobs said otherwise was ignored by the engine).
void applyPreset(Settings& settings, Preset preset);

// The world-unit knobs (SsaoSettings::radius and range, SsrSettings::thickness and
// maxDistance) default to values chosen for a scene the size of the courtyard demo, whose
// bounds diagonal is about kReferenceSceneSize. scaleToScene() multiplies each of them by
// sceneSize / kReferenceSceneSize (sceneSize: SceneFeatures::size, the drawn bounds'
// diagonal; <= 0 or non-finite leaves them alone), so the same scene in centimetres or in
// kilometres gets the same picture (docs/scale.md). Values set after it are kept as given:
// the CLI applies --ao-radius and --ssr-thickness afterwards.
inline constexpr float kReferenceSceneSize = 30.0f;
void scaleToScene(Settings& settings, float sceneSize);
// Default settings at this size with the preset's knobs.
Settings presetSettings(Preset preset, uint32_t width = 1280, uint32_t height = 720);

// Throws gloam::Error naming the bad value (zero size, a size over `maxDimension` per side,
// knobs out of range, ...). The frame planner checks the device's limits (planFrame).
void validate(const Settings& settings, uint32_t maxDimension);

}  // namespace gloam
