// Planning from what the materials really hold (issue 15): a texture's channel range, measured
// once at load, decides with the factors whether reflections, emission and the alpha test are
// needed, and the plan's notes name the material that made a pass necessary.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "gloam/error.hpp"
#include "gloam/frame_plan.hpp"
#include "gloam/scene.hpp"
#include "test_limits.h"

using namespace gloam;
using gloam::test::hasNote;
using gloam::test::lavapipeLimits;

namespace {

// A 4x4 texture whose every texel is `fill`, with texel 5 replaced by `odd`.
Texture texture(std::array<uint8_t, 4> fill, std::array<uint8_t, 4> odd) {
  Texture t;
  t.name = "t";
  t.width = 4;
  t.height = 4;
  t.srgb = false;
  t.rgba.resize(4 * 4 * 4);
  for (size_t i = 0; i < 16; ++i)
    for (size_t c = 0; c < 4; ++c) t.rgba[4 * i + c] = i == 5 ? odd[c] : fill[c];
  t.range = measureRange(t);
  return t;
}

// One quad drawn with one material (and that material's textures).
Scene quad(const Material& m, std::vector<Texture> textures) {
  Scene s;
  s.name = "quad";
  Mesh mesh;
  mesh.name = "quad";
  for (glm::vec3 p :
       {glm::vec3(0, 0, 0), glm::vec3(1, 0, 0), glm::vec3(1, 1, 0), glm::vec3(0, 1, 0)}) {
    Vertex v;
    v.position = p;
    mesh.vertices.push_back(v);
  }
  mesh.indices = {0, 1, 2, 0, 2, 3};
  s.meshes.push_back(mesh);
  s.materials.push_back(m);
  s.textures = std::move(textures);
  s.draws.push_back({0, 0, glm::mat4(1.0f)});
  s.validate();
  return s;
}

FramePlan planOf(const Scene& s, Settings settings = {}) {
  settings.width = 160;
  settings.height = 90;
  return planFrame(s.features(), settings, lavapipeLimits());
}


}  // namespace

TEST(TextureRange, IsEachChannelsSmallestAndLargestTexel) {
  const Texture t = texture({10, 200, 30, 255}, {40, 5, 30, 0});
  EXPECT_EQ(t.range.min, (std::array<uint8_t, 4>{10, 5, 30, 0}));
  EXPECT_EQ(t.range.max, (std::array<uint8_t, 4>{40, 200, 30, 255}));
  Texture empty;
  EXPECT_EQ(measureRange(empty), TextureRange{});  // nothing to measure: "could be anything"
}

TEST(MaterialPlan, TexturedRoughnessPlansReflectionsAndNamesTheMaterial) {
  // Factor 1 (the glTF default) and a metallic-roughness texture that is rough except one
  // smooth texel: the factor alone said "no SSR".
  Material m;
  m.name = "Bottle";
  m.roughness = 1.0f;
  m.metallicRoughnessTexture = 0;
  const Scene smooth = quad(m, {texture({0, 255, 0, 255}, {0, 26, 0, 255})});
  const SceneFeatures f = smooth.features();
  EXPECT_NEAR(f.minRoughness, 26.0f / 255.0f, 1e-6f);
  const FramePlan p = planOf(smooth);
  EXPECT_TRUE(p.has(PassId::Reflections));
  EXPECT_TRUE(hasNote(p, "material 0 'Bottle'")) << "the SSR note names the material";
  EXPECT_TRUE(hasNote(p, "26/255"));

  // Every texel fully rough: still no reflections, whatever the texture's size.
  const Scene rough = quad(m, {texture({0, 255, 0, 255}, {0, 255, 0, 255})});
  EXPECT_FLOAT_EQ(rough.features().minRoughness, 1.0f);
  EXPECT_FALSE(planOf(rough).has(PassId::Reflections));

  // The factor still scales the texture: 0.5 x 230/255 is above the default cutoff.
  m.roughness = 0.5f;
  const Scene half = quad(m, {texture({0, 255, 0, 255}, {0, 230, 0, 255})});
  EXPECT_NEAR(half.features().minRoughness, 0.5f * 230.0f / 255.0f, 1e-6f);
  Settings s;
  s.ssr.roughnessCutoff = 0.4f;
  EXPECT_FALSE(planOf(half, s).has(PassId::Reflections));
  s.ssr.roughnessCutoff = 0.46f;
  EXPECT_TRUE(planOf(half, s).has(PassId::Reflections));

  // A texture whose range is unknown (default TextureRange: 0..255) plans conservatively.
  Texture unknown = texture({0, 255, 0, 255}, {0, 255, 0, 255});
  unknown.range = TextureRange{};
  m.roughness = 1.0f;
  EXPECT_TRUE(planOf(quad(m, {unknown})).has(PassId::Reflections));
}

TEST(MaterialPlan, EmissiveTextureWithZeroFactorPlansNoEmissiveWork) {
  Material m;
  m.name = "Lamp";
  m.emissiveTexture = 0;
  m.emissiveFactor = glm::vec3(0.0f);  // the glTF default: the texture is multiplied by 0
  const Texture bright = texture({255, 255, 255, 255}, {255, 255, 255, 255});
  Settings all;
  all.aovs = AovSet::all();
  const Scene dark = quad(m, {bright});
  EXPECT_FALSE(dark.features().emissive);
  const FramePlan p = planOf(dark, all);
  EXPECT_FALSE(p.has(PassId::EmissiveCopy));
  EXPECT_FALSE(p.aovs.has(Aov::Emissive));
  EXPECT_TRUE(hasNote(p, "no drawn material emits"));

  // A factor with a texture that is black in every channel the factor lights: no emission.
  m.emissiveFactor = glm::vec3(1.0f, 0.0f, 0.0f);
  EXPECT_FALSE(quad(m, {texture({0, 255, 255, 255}, {0, 255, 255, 255})}).features().emissive);
  // One red texel is enough, and the note says which material.
  const Scene lit = quad(m, {texture({0, 0, 0, 255}, {9, 0, 0, 255})});
  EXPECT_TRUE(lit.features().emissive);
  const FramePlan q = planOf(lit, all);
  EXPECT_TRUE(q.has(PassId::EmissiveCopy));
  EXPECT_TRUE(hasNote(q, "material 0 'Lamp'"));
  // Strength 0 switches it off again.
  m.emissiveStrength = 0.0f;
  EXPECT_FALSE(quad(m, {texture({0, 0, 0, 255}, {9, 0, 0, 255})}).features().emissive);
  // An explicit request still gets its (all 0) layer rather than an error.
  Settings asked;
  asked.aovs = AovSet::of({Aov::Beauty, Aov::Emissive});
  EXPECT_TRUE(planOf(dark, asked).has(PassId::EmissiveCopy));
}

// Draws whose material samples no texture are counted: they take the G-buffer pipeline
// without texture fetches.
TEST(MaterialPlan, UntexturedDrawsAreCounted) {
  Material plain;
  const Scene untextured = quad(plain, {});
  EXPECT_EQ(untextured.features().opaqueDraws, 1u);
  EXPECT_EQ(untextured.features().untexturedOpaqueDraws, 1u);
  Material mapped;
  mapped.occlusionTexture = 0;
  const Scene textured = quad(mapped, {texture({255, 255, 255, 255}, {255, 255, 255, 255})});
  EXPECT_EQ(textured.features().untexturedOpaqueDraws, 0u);
  Material leaves;
  leaves.alphaMode = AlphaMode::Mask;
  leaves.baseColorTexture = 0;
  const Scene holes = quad(leaves, {texture({255, 255, 255, 255}, {255, 255, 255, 0})});
  EXPECT_EQ(holes.features().maskDraws, 1u);
  EXPECT_EQ(holes.features().untexturedMaskDraws, 0u);
}

TEST(MaterialPlan, MaskWithoutAnyTexelBelowTheCutoffIsDrawnOpaque) {
  Material m;
  m.name = "Leaves";
  m.alphaMode = AlphaMode::Mask;
  m.alphaCutoff = 0.5f;
  m.baseColorTexture = 0;
  const Scene solid = quad(m, {texture({255, 255, 255, 255}, {255, 255, 255, 200})});
  EXPECT_FALSE(solid.alphaTested(solid.draws[0]));
  EXPECT_EQ(solid.features().maskDraws, 0u);
  EXPECT_EQ(solid.features().opaqueDraws, 1u);
  const Scene holes = quad(m, {texture({255, 255, 255, 255}, {255, 255, 255, 0})});
  EXPECT_TRUE(holes.alphaTested(holes.draws[0]));
  EXPECT_EQ(holes.features().maskDraws, 1u);
  EXPECT_TRUE(hasNote(planOf(holes), "material 0 'Leaves'"));
  // 128/255 = 0.50196 is above a cutoff of 0.5 by more than the GPU's unorm rounding: kept
  // everywhere, so drawn opaque; with the cutoff just above it, the test is back.
  const Scene edge = quad(m, {texture({255, 255, 255, 255}, {255, 255, 255, 128})});
  EXPECT_FALSE(edge.alphaTested(edge.draws[0]));
  Material higher = m;
  higher.alphaCutoff = 0.5021f;
  const Scene above = quad(higher, {texture({255, 255, 255, 255}, {255, 255, 255, 128})});
  EXPECT_TRUE(above.alphaTested(above.draws[0]));
  // Vertex colours can lower alpha anywhere: not measured, so the test stays.
  Scene coloured = quad(m, {texture({255, 255, 255, 255}, {255, 255, 255, 255})});
  coloured.meshes[0].vertexColors = true;
  EXPECT_TRUE(coloured.alphaTested(coloured.draws[0]));
}

TEST(MaterialPlan, TransmissionPlansRefractionOnlyWhereLightPassesThrough) {
  // A transmitting material leaves the G-buffer for the translucent pass and plans the
  // refraction source; the note names the material.
  Material m;
  m.name = "Glass";
  m.roughness = 0.0f;
  m.transmission = 1.0f;
  const Scene glass = quad(m, {});
  const SceneFeatures f = glass.features();
  EXPECT_TRUE(glass.transmits(0));
  EXPECT_EQ(f.transmissionDraws, 1u);
  EXPECT_EQ(f.blendDraws, 1u);
  EXPECT_EQ(f.opaqueDraws, 0u);
  EXPECT_FLOAT_EQ(f.minRoughness, 1.0f) << "glass is not in the G-buffer: it plans no SSR";
  const FramePlan p = planOf(glass);
  EXPECT_TRUE(p.has(PassId::Refraction));
  EXPECT_TRUE(p.has(PassId::Translucent));
  EXPECT_TRUE(hasNote(p, "material 0 'Glass'"));
  const auto at = [&](PassId id) {
    return std::find(p.passes.begin(), p.passes.end(), id) - p.passes.begin();
  };
  EXPECT_LT(at(PassId::Refraction), at(PassId::Translucent));
  EXPECT_EQ(p.refractionLevels, 1u) << "smooth glass needs no blurred levels";
  m.roughness = 0.3f;
  const FramePlan rough = planOf(quad(m, {}));
  EXPECT_EQ(rough.refractionLevels, Settings{}.refractionLevels);
  EXPECT_NEAR(quad(m, {}).features().maxTransmissionRoughness, 0.3f, 1e-6f);
  m.roughness = 0.0f;

  // Off: the pane is still drawn (as its base layer) by the translucent pass, no source.
  Settings off;
  off.refractionLevels = 0;
  const FramePlan q = planOf(glass, off);
  EXPECT_FALSE(q.has(PassId::Refraction));
  EXPECT_TRUE(q.has(PassId::Translucent));
  EXPECT_TRUE(hasNote(q, "refraction off"));
  Settings absurd;
  absurd.refractionLevels = 13;
  EXPECT_THROW(planOf(glass, absurd), Error);

  // A transmission texture that is black everywhere lets nothing through: an opaque draw.
  m.transmissionTexture = 0;
  const Scene black = quad(m, {texture({0, 255, 255, 255}, {0, 0, 0, 255})});
  EXPECT_FALSE(black.transmits(0));
  EXPECT_EQ(black.features().transmissionDraws, 0u);
  EXPECT_FALSE(planOf(black).has(PassId::Refraction));
  // One texel that lets light through is enough.
  EXPECT_TRUE(quad(m, {texture({0, 0, 0, 255}, {1, 0, 0, 255})}).transmits(0));
  // Factor 0 (the glTF default) transmits nothing, whatever the texture.
  m.transmission = 0.0f;
  EXPECT_FALSE(quad(m, {texture({255, 0, 0, 255}, {255, 0, 0, 255})}).transmits(0));
}
