// The built-in demo scene and the scene model's validation.
#include <gtest/gtest.h>

#include "gloam/error.hpp"
#include "gloam/scene.hpp"

#include <glm/glm.hpp>
#include <vector>

using namespace gloam;

TEST(DemoScene, CourtyardIsDeterministicAndSizedForRealWork) {
  Scene a = Scene::demo("courtyard");
  Scene b = Scene::demo("courtyard");
  ASSERT_EQ(a.lights.size(), b.lights.size());
  for (size_t i = 0; i < a.lights.size(); ++i) {
    EXPECT_EQ(a.lights[i].position, b.lights[i].position);
    EXPECT_EQ(a.lights[i].color, b.lights[i].color);
  }
  EXPECT_EQ(a.triangleCount(), b.triangleCount());
  EXPECT_GE(a.triangleCount(), 50000u);
  EXPECT_LE(a.triangleCount(), 200000u);
  EXPECT_NE(a.geometryId(), b.geometryId());  // distinct objects, distinct uploads
}

TEST(DemoScene, FeaturesCoverWhatLaterPassesNeed) {
  Scene s = Scene::demo("courtyard");
  SceneFeatures f = s.features();
  EXPECT_GT(f.opaqueDraws, 10u);
  EXPECT_GE(f.maskDraws, 1u);   // the grille
  EXPECT_GE(f.blendDraws, 1u);  // translucent panes
  EXPECT_TRUE(f.emissive);
  EXPECT_LE(f.minRoughness, 0.01f);  // the roughness sweep starts at 0
  EXPECT_EQ(f.lights, 65u);          // 64 point lights + the sun
  int metal = 0, dielectric = 0;
  for (const Material& m : s.materials) {
    if (m.metallic >= 1.0f) ++metal;
    if (m.metallic <= 0.0f) ++dielectric;
  }
  EXPECT_GE(metal, 8);
  EXPECT_GE(dielectric, 8);
  ASSERT_GE(s.cameras.size(), 1u);
}

TEST(DemoScene, LightCountAndSeedAreHonoured) {
  DemoOptions o;
  o.lights = 7;
  Scene s = Scene::demo("courtyard", o);
  size_t points = 0;
  for (const Light& l : s.lights) points += l.type == LightType::Point;
  EXPECT_EQ(points, 7u);
  o.seed = 2;
  Scene t = Scene::demo("courtyard", o);
  bool differs = false;
  for (size_t i = 0; i < s.lights.size(); ++i)
    differs |= s.lights[i].position != t.lights[i].position;
  EXPECT_TRUE(differs);
  o.lights = 0;
  EXPECT_NO_THROW(Scene::demo("courtyard", o));
  // Bounded like a loaded file's lights, before any is built (2^32 of them were 3.6 GB).
  o.lights = 4294967295u;
  EXPECT_THROW(Scene::demo("courtyard", o), Error);
}

// "lights" (the many-small-lights benchmark scene): 121 cubes on a floor, exactly `lights`
// point lights of range 2 and nothing else, each moving on its own circle of radius 0.4 m
// (one turn per 4 s) when the scene is animated; deterministic for a seed.
TEST(DemoScene, ManyLightsCirclesInAFixedPattern) {
  DemoOptions o;
  o.lights = 300;
  Scene s = Scene::demo("lights", o);
  EXPECT_EQ(s.draws.size(), 122u);
  ASSERT_EQ(s.lights.size(), 300u);
  for (const Light& l : s.lights) {
    EXPECT_EQ(l.type, LightType::Point);
    EXPECT_FLOAT_EQ(l.range, 2.0f);
  }
  ASSERT_EQ(s.animations.size(), 1u);
  EXPECT_FLOAT_EQ(s.animations[0].duration(), 4.0f);
  Scene t = Scene::demo("lights", o);
  std::vector<glm::vec3> start;
  for (size_t i = 0; i < s.lights.size(); ++i) {
    EXPECT_EQ(s.lights[i].position, t.lights[i].position);
    start.push_back(s.nodes[i].translation);  // the circle's centre
  }
  s.animate(1.0f);
  size_t moved = 0;
  for (size_t i = 0; i < s.lights.size(); ++i) {
    const glm::vec3 d = s.lights[i].position - start[i];
    EXPECT_NEAR(d.y, 0.0f, 1e-5f);
    // On the circle's chords: between cos(pi/8) x 0.4 and 0.4 from the centre.
    const float r = glm::length(glm::vec2(d.x, d.z));
    EXPECT_LE(r, 0.4f + 1e-4f);
    EXPECT_GE(r, 0.4f * 0.92f);
    moved += glm::length(s.lights[i].position - t.lights[i].position) > 0.05f;
  }
  EXPECT_GT(moved, 250u);
  s.animate(4.0f);
  t.animate(0.0f);
  for (size_t i = 0; i < s.lights.size(); ++i)
    EXPECT_LT(glm::length(s.lights[i].position - t.lights[i].position), 1e-4f) << "a full turn";
  o.lights = 0;
  EXPECT_TRUE(Scene::demo("lights", o).animations.empty());
}

TEST(DemoScene, UnknownNameIsAClearError) {
  try {
    Scene::demo("atrium");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'atrium'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("courtyard"), std::string::npos);
  }
}

TEST(SceneValidation, NamesTheBadElement) {
  Scene s = Scene::demo("courtyard");
  s.meshes[0].indices[5] = 1u << 30;
  try {
    s.validate();
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("points past vertex count"), std::string::npos)
        << e.what();
  }
  Scene t = Scene::demo("courtyard");
  t.meshes[1].vertices[3].position.x = NAN;
  EXPECT_THROW(t.validate(), Error);
  Scene u = Scene::demo("courtyard");
  u.draws[0].material = 9999;
  EXPECT_THROW(u.validate(), Error);
  Scene empty;
  EXPECT_THROW(empty.validate(), Error);
}

TEST(SceneBounds, CoverEveryDrawAndDefaultCameraSeesThem) {
  Scene s = Scene::demo("courtyard");
  Bounds b = s.bounds();
  ASSERT_FALSE(b.empty());
  EXPECT_GT(b.max.x - b.min.x, 5.0f);
  Camera c = s.defaultCamera();
  glm::vec3 centre = 0.5f * (b.min + b.max);
  glm::vec4 clip = c.projection(16.0f / 9.0f) * c.view() * glm::vec4(centre, 1.0f);
  ASSERT_GT(clip.w, 0.0f);
  EXPECT_LT(std::abs(clip.x / clip.w), 0.05f);
  EXPECT_LT(std::abs(clip.y / clip.w), 0.05f);
}
