#include "frame/frame_builder.h"

#include <algorithm>

#include "graph/executor.h"
#include "passes/debug_view_pass.h"
#include "passes/depth_back_pass.h"
#include "passes/depth_pyramid_pass.h"
#include "passes/forward_pass.h"
#include "passes/gbuffer_pass.h"
#include "passes/light_culling_pass.h"
#include "passes/light_volume_pass.h"
#include "passes/refraction_pass.h"
#include "passes/shading_pass.h"
#include "passes/shadow_pass.h"
#include "passes/ssao_pass.h"
#include "passes/ssr_pass.h"
#include "passes/tonemap_pass.h"
#include "shared/gpu_types.h"
#include "shared/probe.h"
#include "vk/resources.h"

namespace gloam {

namespace {

// A copy into a new image of the same format: the whole image (the emissive copy), or its
// `width` x `height` region `offset` pixels in from its corner (the guard band's crop).
graph::ImageRef addCopy(graph::FrameGraph& g, const std::string& pass, graph::ImageRef src,
                        const std::string& dstName, uint32_t offset = 0, uint32_t width = 0,
                        uint32_t height = 0) {
  graph::ImageRef dst;
  g.addPass(pass, [&](graph::PassBuilder& b) {
    graph::ImageInfo info = g.resource(src).image;
    info.name = dstName;
    if (width) info.width = width, info.height = height;
    dst = b.createImage(info);
    b.use(src, vk::Use::TransferSrc);
    b.use(dst, vk::Use::TransferDst);
    b.execute([=](graph::PassContext& c) {
      VkImageCopy copy{};
      copy.srcSubresource = copy.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
      copy.srcOffset = {int32_t(offset), int32_t(offset), 0};
      copy.extent = {info.width, info.height, 1};
      vkCmdCopyImage(c.cmd(), c.imageHandle(src), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                     c.imageHandle(dst), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
    });
  });
  return dst;
}

// The W x H centre of an image of the internal extent, `band` pixels in from its corner.
graph::ImageRef addCrop(graph::FrameGraph& g, graph::ImageRef src, uint32_t band,
                        const Settings& s) {
  return addCopy(g, "guard_band/crop", src, g.resource(src).name() + "_view", band, s.width,
                 s.height);
}

// The image a debug view reads (the plan guarantees it exists).
graph::ImageRef viewSource(View v, const FrameOutputs& o) {
  switch (v) {
    case View::Albedo:
    case View::Cascades:  // tinted albedo luminance
      return o.gbuffer0;
    case View::ShadowMap:
      return o.shadowAtlas;
    case View::Normal:
      return o.gbuffer1;
    case View::Roughness:
    case View::Metallic:
      return o.gbuffer2;
    case View::Ao:
      return o.aoFinal;
    case View::AoRaw:
      return o.aoRaw;
    case View::Reflection:
    case View::ReflectionWeight:
      return o.reflectionTemporal ? o.reflectionTemporal : o.reflection;
    case View::Emissive:
      return o.emissive;
    case View::History:
      return o.aoTemporal ? o.aoTemporal : o.reflectionAge;
    case View::DepthBack:
      return o.depthBack;
    case View::FallbackWeight:
      return o.reflectionHits;
    default:
      return o.depth;  // the depth and lights views read depth (or nothing)
  }
}

glm::vec3 vec3Of(const float (&v)[3]) {
  return {v[0], v[1], v[2]};
}

// The world step's changed instance and material records, from the upload ring into the
// scene's buffers. Never culled: the scene's buffers outlive the frame (other views and later
// frames read them). A frame whose step changed nothing records no copy.
void addSceneUpdate(graph::FrameGraph& g, const FrameImports& in) {
  g.addPass("scene_update", [&](graph::PassBuilder& b) {
    b.use(in.upload, vk::Use::TransferSrc);
    b.use(in.scene.instances, vk::Use::TransferDst, graph::Coverage::Partial);
    b.use(in.scene.materials, vk::Use::TransferDst, graph::Coverage::Partial);
    b.sideEffect();
    const graph::BufferRef upload = in.upload, instances = in.scene.instances,
                           materials = in.scene.materials;
    const GpuScene::Updates* updates = in.updates;
    b.execute([=](graph::PassContext& c) {
      if (!updates->instanceCopies.empty())
        vkCmdCopyBuffer(c.cmd(), c.buffer(upload), c.buffer(instances),
                        uint32_t(updates->instanceCopies.size()), updates->instanceCopies.data());
      if (!updates->materialCopies.empty())
        vkCmdCopyBuffer(c.cmd(), c.buffer(upload), c.buffer(materials),
                        uint32_t(updates->materialCopies.size()), updates->materialCopies.data());
    });
  });
}

}  // namespace

FrameOutputs buildFrame(graph::FrameGraph& g, const FramePlan& plan, const Settings& s,
                        const FrameImports& in, const FrameParams& p) {
  FrameOutputs out;
  // The internal extent: the view plus the guard band on each side (the view without one).
  const uint32_t w = plan.width(s), h = plan.height(s);
  const VkFormat hdrFormat =
      s.hdr32 ? VK_FORMAT_R32G32B32A32_SFLOAT : VK_FORMAT_R16G16B16A16_SFLOAT;

  if (in.updates) addSceneUpdate(g, in);

  // Forward baseline: one raster pass lights every fragment with every light.
  if (plan.has(PassId::Forward)) {
    const ForwardPass::Outputs f =
        ForwardPass::add(g, {in.camera, in.lights, in.scene},
                         {w, h, hdrFormat, p.raster, s.gbuffer == GBufferPrecision::Compact,
                          vec3Of(s.ambientSky)});
    out.depth = f.depth;
    out.hdr = f.hdr;
  }

  // G-buffer: rasterize opaque and masked surfaces once; every later pass reads it
  // instead of re-running geometry (the point of deferred shading).
  if (plan.has(PassId::GBuffer)) {
    const GBufferPass::Outputs gb =
        GBufferPass::add(g, {in.camera, in.scene},
                         {w, h, hdrFormat, s.gbuffer, p.raster, plan.velocityTarget});
    out.depth = gb.depth, out.gbuffer0 = gb.gbuffer0, out.gbuffer1 = gb.gbuffer1;
    out.gbuffer2 = gb.gbuffer2, out.hdr = gb.hdr, out.velocity = gb.velocity;
  }

  // Emissive: the HDR target holds only emissive until shading adds light to it.
  if (plan.has(PassId::EmissiveCopy))
    out.emissive = addCopy(g, "emissive_copy", out.hdr, "frame.emissive");

  // Second depth layer: the nearest back faces behind the visible surfaces, so SSAO and SSR
  // know each surface's thickness instead of assuming a constant.
  if (plan.has(PassId::DepthBack))
    out.depthBack = DepthBackPass::add(g, {in.camera, in.scene, out.depth}, {w, h, p.raster.anyMask()});

  // Depth pyramid: per-tile depth bounds for culling, without reading every pixel per tile,
  // and the Hi-Z chain reflections march.
  if (plan.has(PassId::DepthPyramid)) {
    const DepthPyramidPass::Outputs pyr =
        DepthPyramidPass::add(g, out.depth, w, h, plan.pyramidLevels, plan.pyramidFullRes);
    out.pyramidClosest = pyr.closest;
    out.pyramidFarthest = pyr.farthest;
    out.pyramidClosestBase = pyr.closestBase;
  }

  // Light culling: each tile keeps only the lights that can reach its depth range, so
  // shading cost follows lights per tile instead of lights in the scene.
  if (plan.has(PassId::LightCulling))
    out.tiles =
        LightCullingPass::add(
            g,
            {in.camera, in.lights, out.pyramidClosest, out.pyramidFarthest, out.depth,
             out.pyramidClosestBase},
            {w, h, s.tileSize, s.tileCapacity, p.directionalLights, p.lights, s.culling});

  // SSAO: how much ambient light reaches each pixel, from the depth buffer alone; the blur
  // averages the 16 direction sets of the noise tile without crossing silhouettes.
  const SsaoPass::Inputs ssaoIn{in.camera, out.depth,          out.gbuffer1,
                                in.noise,  out.pyramidClosest, out.pyramidFarthest,
                                out.depthBack, out.pyramidClosestBase};
  const SsaoPass::Settings ssaoSettings{w, h, s.ssao};

  // Temporal AO: this frame's AO blended with its reprojected history, so a few rays per frame
  // add up over frames; disoccluded pixels start again from this frame alone. Accumulated
  // before the blur (full resolution), the blur's footprint shrinks as history grows: an old
  // history already averaged the directions the blur would gather from its neighbours.
  const TemporalPass::Inputs temporalIn{in.camera, out.depth, out.gbuffer1,
                                        out.velocity ? out.velocity : in.unusedVelocity,
                                        out.gbuffer2};
  const TemporalPass::Settings temporalSettings{w, h, s.temporal, plan.velocityTarget,
                                                s.ssr.roughnessCutoff};
  const bool temporalAo = plan.has(PassId::AoTemporal);
  const bool beforeBlur = temporalAo && plan.has(PassId::SsaoBlur) && s.temporal.aoBeforeBlur &&
                          s.ssao.resolution == SsaoResolution::Full;
  if (beforeBlur) {
    SsaoPass::Settings shrink = ssaoSettings;
    shrink.shrinkAge = std::max(s.temporal.shrinkAge, 1u);
    // Where the footprint has shrunk to none the blur is a copy: the resolve writes those
    // pixels and lists the tiles left to blur (TemporalSettings::blurTiles).
    TemporalPass::BlurTiles tiles{shrink.shrinkAge, {}, {}, {}};
    const bool listed = s.temporal.blurTiles && shrink.shrinkAge > 1;
    // The resolve fused into the AO pass, which stores the raw AO only where it is shown: the
    // ao_raw AOV or debug view.
    if (listed && s.temporal.fusedResolve && SsaoPass::fusedResolvePossible(ssaoIn, shrink)) {
      const bool raw = plan.aovs.has(Aov::AoRaw) || s.view == View::AoRaw;
      out.aoTemporal = SsaoPass::addAoResolved(g, ssaoIn, shrink, temporalIn, in.history,
                                               temporalSettings, tiles, raw ? &out.aoRaw : nullptr);
    } else {
      out.aoRaw = SsaoPass::addAo(g, ssaoIn, ssaoSettings);
      out.aoTemporal = TemporalPass::addAo(g, temporalIn, out.aoRaw, in.history,
                                           temporalSettings, listed ? &tiles : nullptr);
    }
    const SsaoPass::Listed blurList{tiles.ao, tiles.list, tiles.dispatch};
    out.ao = SsaoPass::addBlur(g, ssaoIn, out.aoTemporal, shrink, listed ? &blurList : nullptr);
  } else {
    if (plan.has(PassId::Ssao)) out.aoRaw = SsaoPass::addAo(g, ssaoIn, ssaoSettings);
    if (plan.has(PassId::SsaoBlur))
      out.ao = SsaoPass::addBlur(g, ssaoIn, out.aoRaw, ssaoSettings);
    if (temporalAo)
      out.aoTemporal = TemporalPass::addAo(g, temporalIn, out.ao ? out.ao : out.aoRaw,
                                           in.history, temporalSettings);
  }
  // What shading multiplies ambient light by: the last of these the frame made.
  const graph::ImageRef aoFinal = beforeBlur     ? out.ao
                                  : out.aoTemporal ? out.aoTemporal
                                  : out.ao         ? out.ao
                                  : out.aoRaw      ? out.aoRaw
                                                   : in.aoWhite;

  out.aoFinal = aoFinal == in.aoWhite ? graph::ImageRef{} : aoFinal;

  // Shadows: depth from each shadowed light into its tile of one atlas, so shading can tell
  // which surfaces a light reaches (planned only for lights that cast onto surfaces).
  if (plan.has(PassId::Shadows))
    out.shadowAtlas = ShadowPass::add(g, {in.scene, p.shadowMaps, p.shadowMapCount},
                                      {plan.shadowAtlasWidth, plan.shadowAtlasHeight,
                                       s.shadows.mapSize, p.raster.anyMask()});
  const graph::ImageRef shadowAtlas = out.shadowAtlas ? out.shadowAtlas : in.aoWhite;

  // Shading: every pixel loops over its tile's lights (or every light, untiled).
  const bool reflections = plan.has(PassId::Reflections);
  if (plan.has(PassId::Shading)) {
    const graph::ImageRef ao = aoFinal;
    // The shadow AOV only when asked for and there are maps (planFrame's check).
    const ShadingPass::Outputs shaded = ShadingPass::add(
        g,
        {in.camera, in.lights, out.tiles, out.depth, out.gbuffer0, out.gbuffer1, out.gbuffer2, ao,
         out.hdr, in.unusedDiffuse, shadowAtlas, in.noise, in.unusedShadow},
        {w, h, plan.tiledShading, s.tileSize, s.tileCapacity, s.hdr32,
         reflections && s.ssr.diffuseOnly, p.directionalLights,
         // The volumes mode shades its point and spot lights in LightVolumePass.
         s.mode == LightingMode::Volumes ? p.directionalLights : p.lights,
         out.shadowAtlas ? s.shadows.contactSteps : 0u,
         out.shadowAtlas && plan.aovs.has(Aov::Shadow), bool(out.shadowAtlas),
         plan.texelLightReads, plan.shadingTileClasses,
         plan.tiledShading && bool(out.shadowAtlas) && plan.shadowLocalLights > 0});
    out.diffuse = shaded.diffuse;
    out.shadow = shaded.shadow;
  }
  // Light volumes (classic deferred): each local light's screen bounds, added to the lit image.
  if (plan.has(PassId::LightVolumes))
    LightVolumePass::add(g,
                         {in.camera, in.lights, out.depth, out.gbuffer0, out.gbuffer1,
                          out.gbuffer2, out.hdr},
                         {w, h, p.directionalLights, p.lights});

  // Reflections: march the lit image through the Hi-Z pyramid for smooth surfaces, then
  // add them, weighted by Fresnel, to the lit image.
  if (reflections) {
    const SsrPass::Inputs ssrIn{
        in.camera,    out.depth,          out.gbuffer0, out.gbuffer1,
        out.gbuffer2, out.pyramidClosest, in.noise,     out.diffuse ? out.diffuse : out.hdr,
        in.unusedHits, out.depthBack,       in.probe,     out.pyramidClosestBase};
    SsrPass::Settings ssrSettings{w, h, s.ssr, p.probe};
    // The fallback-weight view reads the trace's hits image, whose w holds the fallback's share.
    ssrSettings.ssr.readHits |= s.view == View::FallbackWeight;
    const SsrPass::Outputs r = SsrPass::addTrace(g, ssrIn, ssrSettings);
    out.reflection = r.reflection;
    out.reflectionHits = r.hits;
    // Temporal SSR: jittered rays of rough surfaces averaged over frames, history clamped to
    // this frame's neighbourhood so reflections that move unlike their surface do not smear.
    if (plan.has(PassId::SsrTemporal))
      out.reflectionTemporal =
          TemporalPass::addSsr(g, temporalIn, out.reflection, in.history, temporalSettings,
                               &out.reflectionAge, r.list, r.dispatch);
    // Both the accumulated and the single-frame reflection are 0 outside the listed pixels.
    if (plan.has(PassId::Composite))
      SsrPass::addComposite(g, ssrIn, out.reflectionTemporal ? out.reflectionTemporal
                                                            : out.reflection,
                            out.hdr, ssrSettings, s.hdr32, &r);
  }

  // History: this frame's depth and normals, after every pass that tested against the last
  // frame's, for the next frame's temporal passes.
  if (plan.has(PassId::History))
    TemporalPass::addGeometryStore(g, temporalIn, in.history);

  // Translucency: blended surfaces the G-buffer cannot hold, back to front, over the lit
  // opaque image, depth-tested against it.
  // Refraction: the lit opaque image (with its view distances) and blurred levels of it, what
  // transmitting surfaces see through themselves, taken before they are drawn over it.
  uint32_t refractionLevels = 0;
  if (plan.has(PassId::Refraction)) {
    refractionLevels = RefractionPass::levels(w, h, plan.refractionLevels);
    out.refraction =
        RefractionPass::add(g, {in.camera, out.hdr, out.depth}, w, h, refractionLevels);
  }
  if (plan.has(PassId::Translucent))
    TranslucentPass::add(
        g, {in.camera, in.lights, in.drawLights, in.scene, out.depth, out.hdr, p.translucentOrder,
            shadowAtlas, out.refraction ? out.refraction : in.aoWhite, refractionLevels});

  // Tonemap: the display image (PNG, host target); the EXR keeps linear HDR. A debug view
  // shows one AOV in its place.
  if (plan.has(PassId::Tonemap)) out.ldr = TonemapPass::add(g, out.hdr, w, h, s.exposure);
  if (plan.has(PassId::View)) {
    DebugViewPass::Params vp;
    vp.width = w, vp.height = h;
    vp.view = s.view;
    vp.exposure = s.exposure;
    vp.zNear = p.zNear, vp.zFar = p.zFar, vp.ortho = p.ortho;
    vp.tiled = bool(out.tiles);
    vp.tileSize = s.tileSize;
    vp.tilesX = (w + s.tileSize - 1) / s.tileSize;
    vp.capacity = s.tileCapacity;
    const uint32_t local = p.lights - std::min(p.lights, p.directionalLights);
    vp.fullScale = std::max(1u, std::min(s.tileCapacity, local));
    if (s.view == View::History) {
      vp.fullScale = s.temporal.maxHistory;
      vp.ageInRed = !out.aoTemporal;
    }
    vp.cascades = plan.shadowCascades;
    vp.shadowMapSize = s.shadows.mapSize;
    // The shadow-map view reads the atlas alone: a host target showing it needs no G-buffer.
    const graph::ImageRef depth = s.view == View::ShadowMap ? in.aoWhite : out.depth;
    out.ldr = DebugViewPass::add(
        g, {viewSource(s.view, out), depth, out.tiles ? out.tiles : in.lights, in.camera}, vp);
  }
  // Guard band: the display image is the view's W x H centre of the enlarged one, so the PNG,
  // the host target (copied or drawn) and the read-back see the view alone. The other
  // read-back images are cropped by their copies (addReadback).
  if (plan.guardBand > 0 && out.ldr) out.ldr = addCrop(g, out.ldr, plan.guardBand, s);
  return out;
}

const ReadbackItem* ReadbackLayout::find(graph::ImageRef image) const {
  for (const ReadbackItem& i : images)
    if (i.image == image) return &i;
  return nullptr;
}

ReadbackLayout readbackLayout(const graph::FrameGraph& g, const FramePlan& plan,
                              const FrameOutputs& out, const Settings& s) {
  const AovSet& a = plan.aovs;
  ReadbackLayout l;
  // Guard band: images of the internal extent are read back as their W x H centre, the
  // half-size raw AO as its half-size centre (the band is even then); others (the shadow
  // atlas) whole.
  const uint32_t band = plan.guardBand, iw = plan.width(s), ih = plan.height(s);
  auto add = [&](graph::ImageRef ref, bool wanted) {
    if (!ref || !wanted || l.find(ref)) return;
    const graph::ImageInfo& info = g.resource(ref).image;
    ReadbackItem item{ref, l.size, 0, 0, 0, info.width, info.height};
    if (band > 0 && info.width == iw && info.height == ih) {
      item = {ref, l.size, 0, band, band, s.width, s.height};
    } else if (band > 0 && info.width == (iw + 1) / 2 && info.height == (ih + 1) / 2) {
      item = {ref, l.size, 0, band / 2, band / 2, (s.width + 1) / 2, (s.height + 1) / 2};
    }
    item.bytes = uint64_t(item.width) * item.height * vk::formatBytes(info.format);
    l.images.push_back(item);
    l.size += (item.bytes + 255) / 256 * 256;
  };
  add(out.hdr, true);
  add(out.ldr, true);
  add(out.reflectionHits, true);  // planned only when asked for (SsrSettings::readHits)
  add(out.shadowAtlas, s.shadows.readAtlas);
  add(out.depth, a.has(Aov::Depth) || a.has(Aov::Normal));  // normals are 0 where depth is sky
  add(out.gbuffer0, a.has(Aov::Albedo));
  add(out.gbuffer1, a.has(Aov::Normal));
  add(out.gbuffer2, a.has(Aov::Roughness) || a.has(Aov::Metallic));
  add(out.reflectionTemporal ? out.reflectionTemporal : out.reflection, a.has(Aov::Reflection));
  add(out.aoRaw, a.has(Aov::AoRaw));
  add(out.aoFinal, a.has(Aov::Ao));
  add(out.velocity, a.has(Aov::Velocity));
  add(out.aoTemporal, a.has(Aov::History));
  add(out.reflectionAge, a.has(Aov::History));
  add(out.emissive, a.has(Aov::Emissive));
  add(out.shadow, a.has(Aov::Shadow));
  if (out.tiles) {
    const uint64_t tiles = uint64_t((iw + s.tileSize - 1) / s.tileSize) *
                           ((ih + s.tileSize - 1) / s.tileSize);
    l.tilesOffset = l.size;
    l.tilesBytes =
        s.readTileLists ? plan.tileBufferBytes : 4ull * (GLOAM_TILE_HEADER_UINTS + tiles);
    l.size += (l.tilesBytes + 255) / 256 * 256;
  }
  return l;
}

void addReadback(graph::FrameGraph& g, const ReadbackLayout& layout, const FrameOutputs& out,
                 graph::BufferRef buffer) {
  // One copy per image, each hoisted to run as soon as its image is final: an image whose
  // last use is its read-back (the tile lists, the emissive copy) then frees its memory for
  // the rest of the frame. The tile lists go first, right after culling.
  if (layout.tilesBytes) {
    g.addPass("readback/tiles", [&](graph::PassBuilder& b) {
      b.use(out.tiles, vk::Use::TransferSrc);
      b.use(buffer, vk::Use::TransferDst, graph::Coverage::Partial);
      b.sideEffect();
      b.hoist();
      const graph::BufferRef tiles = out.tiles;
      const uint64_t offset = layout.tilesOffset, bytes = layout.tilesBytes;
      b.execute([=](graph::PassContext& c) {
        const VkBufferCopy region{0, offset, bytes};
        vkCmdCopyBuffer(c.cmd(), c.buffer(tiles), c.buffer(buffer), 1, &region);
      });
    });
  }
  for (const ReadbackItem& item : layout.images) {
    std::string name = g.resource(item.image).name();
    if (name.rfind("frame.", 0) == 0) name = name.substr(6);
    g.addPass("readback/" + name, [&](graph::PassBuilder& b) {
      b.use(item.image, vk::Use::TransferSrc);
      b.use(buffer, vk::Use::TransferDst, graph::Coverage::Partial);
      b.sideEffect();
      b.hoist();
      const ReadbackItem it = item;
      b.execute([=](graph::PassContext& c) {
        const vk::Image& img = c.image(it.image);
        VkBufferImageCopy region{};
        region.bufferOffset = it.offset;
        region.imageSubresource = {img.aspect(), 0, 0, 1};
        region.imageOffset = {int32_t(it.x), int32_t(it.y), 0};
        region.imageExtent = {it.width, it.height, 1};
        vkCmdCopyImageToBuffer(c.cmd(), img.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                               c.buffer(buffer), 1, &region);
      });
    });
  }
}

const graph::Resource* PureFrame::image(std::string_view name) const {
  const auto ref = graph.findImage(name);
  return ref ? &graph.resource(*ref) : nullptr;
}

PureFrame describeFrame(const SceneFeatures& features, const Settings& settings,
                        const DeviceLimits& limits, bool readback) {
  PureFrame f;
  f.plan = planFrame(features, settings, limits);
  graph::FrameGraph& g = f.graph;
  const vk::SyncState buffer = vk::SyncState::forBuffer();
  FrameImports in;
  in.camera = g.importBuffer({"camera", 256}, buffer);
  in.lights = g.importBuffer({"lights", 64}, buffer);
  in.drawLights = g.importBuffer({"draw_lights", 64}, buffer);
  in.scene.vertices = g.importBuffer({"vertices", 64}, buffer);
  in.scene.indices = g.importBuffer({"indices", 64}, buffer);
  in.scene.materials = g.importBuffer({"materials", 64}, buffer);
  in.scene.instances = g.importBuffer({"instances", 176}, buffer);
  in.noise = g.importImage({"noise", VK_FORMAT_R8G8B8A8_UNORM, 4, 4}, {});
  in.aoWhite = g.importImage({"ao_white", VK_FORMAT_R8_UNORM, 1, 1}, {});
  in.unusedDiffuse = g.importImage({"unused_diffuse", VK_FORMAT_R16G16B16A16_SFLOAT, 1, 1}, {});
  in.unusedHits = g.importImage({"unused_hits", VK_FORMAT_R32G32B32A32_SFLOAT, 1, 1}, {});
  in.unusedShadow = g.importImage({"unused_shadow", VK_FORMAT_R16_SFLOAT, 1, 1}, {});
  const bool probe = f.plan.has(PassId::Reflections) && settings.ssr.fallback == SsrFallback::Probe;
  const uint32_t probeSize = probe ? settings.ssr.probeSize : 1;
  const uint32_t probeLayers = probe ? uint32_t(GLOAM_PROBE_FACES) : 2u;
  in.probe = g.importImage(
      {"ssr.probe", VK_FORMAT_R16G16B16A16_SFLOAT, probeSize, probeSize, 1, probeLayers},
      vk::SyncState(1, probeLayers));
  if (f.plan.has(PassId::History)) {
    const uint32_t w = f.plan.width(settings), h = f.plan.height(settings);
    if (f.plan.has(PassId::AoTemporal))
      in.history.ao = g.importImage({"history.ao", TemporalPass::kAoFormat, w, h}, {});
    if (f.plan.has(PassId::SsrTemporal)) {
      in.history.ssr = g.importImage({"history.ssr", TemporalPass::kSsrFormat, w, h}, {});
      in.history.ssrAge = g.importImage({"history.ssr_age", TemporalPass::kAgeFormat, w, h}, {});
    }
    in.history.depth = g.importImage({"history.depth", GBufferPass::kDepthFormat, w, h}, {});
    in.history.normal = g.importImage(
        {"history.normal", GBufferPass::layout(settings.gbuffer).formats[1], w, h}, {});
    in.unusedVelocity =
        g.importImage({"unused_velocity", TemporalPass::kVelocityFormat, 1, 1}, {});
  }
  static const std::array<shared::GpuShadowMap, GLOAM_MAX_SHADOW_MAPS> noMaps{};
  static const uint32_t noMapCount = 0;
  FrameParams p;
  p.shadowMaps = &noMaps;
  p.shadowMapCount = &noMapCount;
  p.lights = features.lights;
  p.directionalLights = features.directionalLights;
  p.raster = RasterVariants::of(features);
  f.outputs = buildFrame(g, f.plan, settings, in, p);
  if (readback) {
    const ReadbackLayout l = readbackLayout(g, f.plan, f.outputs, settings);
    addReadback(g, l, f.outputs,
                g.importBuffer({"readback", std::max<uint64_t>(l.size, 1)}, buffer));
  } else {
    g.output(f.outputs.ldr);
  }
  f.compiled = graph::compile(g);
  return f;
}

}  // namespace gloam
