// One declaration per binding, checked against the shaders: every pass's set-0 layout (from
// its resource declarations in the frame graph) must be exactly the bindings its SPIR-V
// declares, read back by SPIRV-Cross reflection. A binding added to a shader but not to the
// pass, a type changed on one side, or a stale declaration fails here without a GPU.
#include <gtest/gtest.h>
#include <spirv_cross/spirv_cross_c.h>

#include <map>
#include <set>

#include "bench/floor_kernels.h"
#include "frame/frame_builder.h"
#include "test_limits.h"

using namespace gloam;

namespace {

using Bindings = std::map<std::pair<uint32_t, uint32_t>, VkDescriptorType>;  // (set, binding)

Bindings reflect(spv::Blob blob) {
  spvc_context ctx = nullptr;
  EXPECT_EQ(spvc_context_create(&ctx), SPVC_SUCCESS);
  spvc_parsed_ir ir = nullptr;
  EXPECT_EQ(spvc_context_parse_spirv(ctx, reinterpret_cast<const SpvId*>(blob.words),
                                     blob.bytes / sizeof(SpvId), &ir),
            SPVC_SUCCESS);
  spvc_compiler compiler = nullptr;
  spvc_context_create_compiler(ctx, SPVC_BACKEND_NONE, ir, SPVC_CAPTURE_MODE_TAKE_OWNERSHIP,
                               &compiler);
  spvc_resources resources = nullptr;
  spvc_compiler_create_shader_resources(compiler, &resources);
  const std::pair<spvc_resource_type, VkDescriptorType> kinds[] = {
      {SPVC_RESOURCE_TYPE_UNIFORM_BUFFER, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER},
      {SPVC_RESOURCE_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
      {SPVC_RESOURCE_TYPE_SEPARATE_IMAGE, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE},
      {SPVC_RESOURCE_TYPE_STORAGE_IMAGE, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE},
      {SPVC_RESOURCE_TYPE_SAMPLED_IMAGE, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER},
  };
  Bindings out;
  for (auto [kind, type] : kinds) {
    const spvc_reflected_resource* list = nullptr;
    size_t count = 0;
    spvc_resources_get_resource_list_for_type(resources, kind, &list, &count);
    for (size_t i = 0; i < count; ++i) {
      const uint32_t set =
          spvc_compiler_get_decoration(compiler, list[i].id, SpvDecorationDescriptorSet);
      const uint32_t binding =
          spvc_compiler_get_decoration(compiler, list[i].id, SpvDecorationBinding);
      // A separate image of dimension Buffer is a uniform texel buffer (textureBuffer).
      const spvc_type t = spvc_compiler_get_type_handle(compiler, list[i].type_id);
      const bool texelBuffer = (kind == SPVC_RESOURCE_TYPE_SEPARATE_IMAGE ||
                                kind == SPVC_RESOURCE_TYPE_STORAGE_IMAGE) &&
                               spvc_type_get_image_dimension(t) == SpvDimBuffer;
      out[{set, binding}] = !texelBuffer ? type
                            : kind == SPVC_RESOURCE_TYPE_STORAGE_IMAGE
                                ? VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER
                                : VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
    }
  }
  spvc_context_destroy(ctx);
  return out;
}

Bindings declared(const std::vector<vk::SetLayout>& sets) {
  Bindings out;
  for (uint32_t s = 0; s < sets.size(); ++s)
    for (const vk::Binding& b : sets[s]) out[{s, b.binding}] = b.type;
  return out;
}

std::string describe(const Bindings& b) {
  std::string s;
  for (const auto& [k, t] : b)
    s += "(" + std::to_string(k.first) + "," + std::to_string(k.second) +
         "):" + std::to_string(int(t)) + " ";
  return s;
}

// Frames that together plan every pass and every shader variant.
std::vector<Settings> everyVariant() {
  std::vector<Settings> out;
  auto add = [&](auto&& edit) {
    Settings s;
    s.width = 64, s.height = 36;
    edit(s);
    out.push_back(s);
  };
  add([](Settings&) {});
  add([](Settings& s) { s.hdr32 = true; });
  add([](Settings& s) { s.ssao.resolution = SsaoResolution::Half; });
  add([](Settings& s) { s.ssr.diffuseOnly = true, s.ssr.readHits = true, s.ssr.hiz = false; });
  add([](Settings& s) { s.ssr.compact = false; });
  add([](Settings& s) { s.ssr.compact = false, s.ssr.hiz = false; });
  add([](Settings& s) { s.tileClasses = false; });  // one tiled dispatch over every pixel
  add([](Settings& s) { s.mode = LightingMode::Deferred; });
  add([](Settings& s) { s.mode = LightingMode::Forward; });
  add([](Settings& s) { s.mode = LightingMode::Volumes; });
  add([](Settings& s) { s.view = View::Emissive; });
  add([](Settings& s) { s.gbuffer = GBufferPrecision::High; });
  add([](Settings& s) { s.culling = CullingMode::Mask; });
  add([](Settings& s) { s.culling = CullingMode::Boxes; });
  // Temporal reuse: the velocity target and both motion sources, before and after the blur.
  add([](Settings& s) {
    s.temporal.ao = s.temporal.ssr = true;
    s.temporal.velocity = VelocitySource::Target;
  });
  add([](Settings& s) {
    s.temporal.ao = s.temporal.ssr = true;
    s.temporal.velocity = VelocitySource::Depth;
    s.temporal.aoBeforeBlur = false;
  });
  // The fused resolve also storing the raw AO (the ao_raw AOV).
  add([](Settings& s) {
    s.temporal.ao = true;
    s.aovs.add(Aov::AoRaw);
  });
  // The resolve in a pass of its own (the default runs it in the SSAO pass).
  add([](Settings& s) {
    s.temporal.ao = true, s.temporal.fusedResolve = false;
    s.temporal.velocity = VelocitySource::Target;
  });
  // The blur over every pixel after the resolve (the default lists the tiles left to blur).
  add([](Settings& s) {
    s.temporal.ao = true, s.temporal.blurTiles = false;
    s.temporal.velocity = VelocitySource::Target;
  });
  add([](Settings& s) { s.shadows.enabled = true; });
  add([](Settings& s) { s.depthLayers = 2; });
  add([](Settings& s) { s.depthLayers = 2, s.ssr.hiz = false; });
  add([](Settings& s) { s.depthLayers = 2, s.ssr.compact = false; });
  // Temporal SSR over every pixel (the per-pixel trace has no list to resolve over).
  add([](Settings& s) { s.temporal.ssr = true, s.ssr.compact = false; });
  add([](Settings& s) {
    s.temporal.ssr = true, s.ssr.compact = false;
    s.temporal.velocity = VelocitySource::Target;
  });
  return out;
}

}  // namespace

TEST(ShaderBindings, EveryPassDeclaresExactlyWhatItsShadersBind) {
  SceneFeatures f;
  f.opaqueDraws = 4, f.maskDraws = 1, f.blendDraws = 1, f.lights = f.localLights = 8;
  f.untexturedOpaqueDraws = 2;  // both opaque pipelines: with and without texture fetches
  f.minRoughness = 0.1f;
  f.directionalLights = 1, f.spotLights = 2;  // with ShadowSettings::enabled: the shadow pass
  std::set<std::string> checked;
  for (const Settings& s : everyVariant()) {
    const PureFrame frame = describeFrame(f, s, test::lavapipeLimits());
    for (const graph::Pass& p : frame.graph.passes()) {
      for (const vk::ComputeProgramDesc& d : p.computePrograms) {
        SCOPED_TRACE(p.name + " / " + d.name);
        const Bindings shader = reflect(d.shader);
        const Bindings pass = declared(d.sets);
        EXPECT_EQ(shader, pass) << "shader " << describe(shader) << "\npass   " << describe(pass);
        checked.insert(d.name);
      }
      for (const vk::GraphicsProgramDesc& d : p.graphicsPrograms) {
        SCOPED_TRACE(p.name + " / " + d.name);
        Bindings shader = reflect(d.vertex);
        for (const auto& [k, t] : reflect(d.fragment)) shader[k] = t;
        const Bindings pass = declared(d.sets);
        EXPECT_EQ(shader, pass) << "shader " << describe(shader) << "\npass   " << describe(pass);
        checked.insert(d.name);
      }
    }
  }
  // The variants above reach every pipeline the engine builds.
  for (const char* name :
       {"gbuffer.opaque", "gbuffer.mask", "gbuffer.opaque.high", "forward.opaque", "forward.mask",
        "depth_pyramid", "light_culling.tile16", "light_culling.mask.tile16",
        "light_culling.boxes.tile16", "ssao.4x3",
        "ssao.half.4x3", "ssao_blur",
        "ssao_blur.half_upsample", "shading.tiled", "shading.tiled.lit", "shading.tiled.empty",
        "shading.classify", "shading.deferred", "ssr.hiz", "ssr.linear",
        "ssr_composite", "translucent", "tonemap", "debug_view", "gbuffer.opaque.velocity",
        "gbuffer.mask.velocity", "temporal.ao.velocity", "temporal.ao.depth",
        "temporal.ssr.velocity.clamp", "temporal.ssr.depth.clamp",
        "temporal.ssr.velocity.clamp.compact", "temporal.ssr.depth.clamp.compact", "ssao_blur.shrink8",
        "temporal.ao.velocity.tiles8", "ssao_blur.shrink8.tiles",
        "shadows.depth", "shadows.depth_mask", "gbuffer.opaque.untextured",
        "forward.opaque.untextured", "ssr.hiz.compact", "ssr.linear.compact", "ssr.classify",
        "depth_back.opaque", "depth_back.mask", "ssao.back.4x3", "ssr.hiz.back.compact",
        "ssr.linear.back.compact", "ssr.hiz.back", "ssr_composite.compact"})
    EXPECT_TRUE(checked.count(name)) << name << " was not checked";
}

// The G-buffer pass builds only the pipelines its draws need: opaque or alpha-tested, each
// with texture fetches or (materials that sample no texture) without.
TEST(ShaderBindings, SceneDrawPipelinesAreTheOnesTheDrawsNeed) {
  const auto pipelines = [](uint32_t opaque, uint32_t untexturedOpaque, uint32_t mask,
                            uint32_t untexturedMask) {
    SceneFeatures f;
    f.opaqueDraws = opaque, f.untexturedOpaqueDraws = untexturedOpaque;
    f.maskDraws = mask, f.untexturedMaskDraws = untexturedMask;
    Settings s;
    s.width = 64, s.height = 36;
    std::set<std::string> names;
    const PureFrame frame = describeFrame(f, s, test::lavapipeLimits());
    for (const graph::Pass& p : frame.graph.passes())
      if (p.name == "gbuffer")
        for (const vk::GraphicsProgramDesc& d : p.graphicsPrograms) names.insert(d.name);
    return names;
  };
  using Names = std::set<std::string>;
  EXPECT_EQ(pipelines(3, 0, 0, 0), (Names{"gbuffer.opaque"}));
  EXPECT_EQ(pipelines(3, 3, 0, 0), (Names{"gbuffer.opaque.untextured"}));
  EXPECT_EQ(pipelines(3, 1, 0, 0), (Names{"gbuffer.opaque", "gbuffer.opaque.untextured"}));
  EXPECT_EQ(pipelines(0, 0, 2, 1),
            (Names{"gbuffer.opaque", "gbuffer.mask", "gbuffer.mask.untextured"}));
  EXPECT_EQ(pipelines(2, 2, 1, 0), (Names{"gbuffer.opaque.untextured", "gbuffer.mask"}));
  EXPECT_EQ(pipelines(0, 0, 0, 0), (Names{"gbuffer.opaque"}));  // an empty frame's pass
}

TEST(ShaderBindings, EveryFloorKernelDeclaresExactlyWhatItsShaderBinds) {
  // The floor kernels of `gloam bench --floor` (engine/src/bench/floor_kernels.h), every
  // variant, on pure imports: their declarations against their SPIR-V, as for the frame.
  graph::FrameGraph g;
  auto image = [&](const char* name, VkFormat f, uint32_t mips = 1) {
    return g.importImage({name, f, 16, 8, mips}, vk::SyncState(mips, 1));
  };
  auto buffer = [&](const char* name) {
    return g.importBuffer({name, 256}, vk::SyncState::forBuffer());
  };
  const graph::ImageRef depth = image("depth", VK_FORMAT_R32_SFLOAT);
  const graph::ImageRef pyramid = image("pyramid", VK_FORMAT_R32_SFLOAT, 3);
  const graph::ImageRef pyramid2 = image("pyramid2", VK_FORMAT_R32_SFLOAT, 3);
  for (VkFormat f : {VK_FORMAT_R16_SFLOAT, VK_FORMAT_R32_SFLOAT, VK_FORMAT_R16G16B16A16_SFLOAT,
                     VK_FORMAT_R8G8B8A8_UNORM})
    floors::addTaps(g, "floor/taps" + std::to_string(int(f)), {{depth, 3}, {depth, 1}},
                    {image("out", f)});
  floors::addTaps(g, "floor/taps_two", {{pyramid, 4, 2, 1, 0}}, {pyramid2, 1}, {pyramid, 1});
  for (VkFormat hdr : {VK_FORMAT_R16G16B16A16_SFLOAT, VK_FORMAT_R32G32B32A32_SFLOAT}) {
    floors::addGBuffer(g, "floor/gbuffer" + std::to_string(int(hdr)), 16, 8, hdr);
    const graph::ImageRef rgba8 = image("rgba8", VK_FORMAT_R8G8B8A8_UNORM);
    floors::addShading(g, "floor/shading" + std::to_string(int(hdr)),
                       {buffer("lights"), depth, rgba8, image("rg16", VK_FORMAT_R16G16_SNORM), rgba8,
                        image("ao", VK_FORMAT_R16_SFLOAT), image("hdr", hdr)},
                       4);
  }
  floors::addCulling(g, "floor/culling", buffer("spheres"), 4, pyramid, pyramid2, 1, 2, 1);
  floors::addBlur(g, "floor/blur", image("ao_raw", VK_FORMAT_R16_SFLOAT), depth,
                  image("normals", VK_FORMAT_R16G16_SNORM), image("ao", VK_FORMAT_R16_SFLOAT));
  std::set<std::string> checked;
  for (const graph::Pass& p : g.passes())
    for (const vk::ComputeProgramDesc& d : p.computePrograms) {
      SCOPED_TRACE(p.name + " / " + d.name);
      const Bindings shader = reflect(d.shader);
      const Bindings pass = declared(d.sets);
      EXPECT_EQ(shader, pass) << "shader " << describe(shader) << "\npass   " << describe(pass);
      checked.insert(d.name.substr(0, d.name.find('.', d.name.find('.') + 1)));
    }
  for (const char* name : {"floor_taps.r16f", "floor_taps.r32f", "floor_taps.rgba16f",
                           "floor_taps.rgba8", "floor_gbuffer", "floor_gbuffer.hdr32",
                           "floor_shading.4", "floor_shading.hdr32", "floor_culling", "floor_blur"})
    EXPECT_TRUE(checked.count(name)) << name << " was not checked";
}
