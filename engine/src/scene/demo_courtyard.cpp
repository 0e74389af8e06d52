// The built-in "courtyard": a 20 m x 20 m stone court that exercises every stage of the frame
// -- a wall corner and stacked boxes for AO, a floating box for SSAO's range check, fluted
// columns and arches for fine normals, two sphere rows sweeping roughness for the BRDF and
// reflections, an alpha-mask grille, two blended panes, an emissive lamp and many coloured
// point lights for tiled culling. Deterministic for given DemoOptions.
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "gloam/error.hpp"
#include "gloam/scene.hpp"
#include "scene/mesh_builders.h"

namespace gloam {

namespace {

using scene::addArch;
using scene::addBox;
using scene::addFlutedColumn;
using scene::addPlane;
using scene::addQuad;
using scene::addSteps;
using scene::addUvSphere;
using scene::transformVertices;

constexpr float kPi = 3.14159265358979f;
constexpr uint32_t kMaxCrowd = 1'000'000;

// PCG32 (O'Neill): a few lines, and unlike std:: distributions its output is the same on
// every standard library, so a seed names the same scene everywhere.
class Pcg32 {
 public:
  explicit Pcg32(uint64_t seed) {
    next();
    state_ += seed;
    next();
  }
  uint32_t next() {
    const uint64_t old = state_;
    state_ = old * 6364136223846793005ull + kIncrement;
    const auto xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
    const auto rot = static_cast<uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
  }
  // Uniform in [lo, hi), from the top 24 bits (exactly representable in a float).
  float uniform(float lo, float hi) {
    return lo + (hi - lo) * static_cast<float>(next() >> 8) * (1.0f / 16777216.0f);
  }

 private:
  static constexpr uint64_t kIncrement = 1442695040888963407ull;
  uint64_t state_ = 0;
};

glm::vec3 hsvToRgb(float h, float s, float v) {
  const glm::vec3 phase = glm::fract(glm::vec3(h) + glm::vec3(1.0f, 2.0f / 3.0f, 1.0f / 3.0f));
  const glm::vec3 k = glm::abs(phase * 6.0f - 3.0f);
  return v * glm::mix(glm::vec3(1.0f), glm::clamp(k - 1.0f, 0.0f, 1.0f), s);
}

Material material(std::string name, glm::vec4 baseColor, float metallic, float roughness) {
  Material m;
  m.name = std::move(name);
  m.baseColorFactor = baseColor;
  m.metallic = metallic;
  m.roughness = roughness;
  return m;
}

glm::mat4 translate(glm::vec3 t) {
  return glm::translate(glm::mat4(1.0f), t);
}
glm::mat4 rotateY(float radians) {
  return glm::rotate(glm::mat4(1.0f), radians, glm::vec3(0.0f, 1.0f, 0.0f));
}

// Dark iron with an 8 x 8 grid of round holes (alpha 0): the one alpha-mask surface.
Texture grilleTexture() {
  constexpr uint32_t kSize = 64;
  constexpr uint32_t kCell = 8;
  constexpr float kHoleRadius = 2.9f;
  Texture t;
  t.name = "grille_holes";
  t.width = kSize;
  t.height = kSize;
  t.srgb = true;
  t.rgba.resize(size_t{kSize} * kSize * 4);
  for (uint32_t y = 0; y < kSize; ++y) {
    for (uint32_t x = 0; x < kSize; ++x) {
      const glm::vec2 inCell(float(x % kCell) + 0.5f, float(y % kCell) + 0.5f);
      const bool hole = glm::length(inCell - glm::vec2(kCell * 0.5f)) < kHoleRadius;
      uint8_t* px = &t.rgba[(size_t{y} * kSize + x) * 4];
      px[0] = 92;
      px[1] = 94;
      px[2] = 100;
      px[3] = hole ? 0 : 255;
    }
  }
  t.range = measureRange(t);
  return t;
}

class CourtyardBuilder {
 public:
  explicit CourtyardBuilder(Scene& s) : s_(s) {}

  uint32_t add(Material m) {
    s_.materials.push_back(std::move(m));
    return static_cast<uint32_t>(s_.materials.size() - 1);
  }
  uint32_t add(Mesh m) {
    s_.meshes.push_back(std::move(m));
    return static_cast<uint32_t>(s_.meshes.size() - 1);
  }
  void draw(uint32_t mesh, uint32_t mat, const glm::mat4& transform = glm::mat4(1.0f)) {
    s_.draws.push_back({mesh, mat, transform});
  }
  // Opaque geometry built in world space, one mesh and one draw per material.
  void drawStatic(Mesh m, Material mat) { draw(add(std::move(m)), add(std::move(mat))); }

 private:
  Scene& s_;
};

Mesh named(const char* name) {
  Mesh m;
  m.name = name;
  return m;
}

// Layout (metres, y up): the floor spans x, z in [-10, 10]; the back wall stands behind
// z = -10 and the left wall behind x = -10, meeting in the corner at (-10, -10).
constexpr float kHalf = 10.0f;
constexpr float kWallHeight = 6.0f;
constexpr float kWallThickness = 0.6f;
constexpr float kColumnRadius = 0.35f;
constexpr float kColumnHeight = 4.0f;
constexpr float kColonnadeLine = -8.5f;  // z of the back row, x of the left row
constexpr float kColumnStations[] = {-5.5f, -2.5f, 0.5f, 3.5f};

void buildArchitecture(CourtyardBuilder& b) {
  Mesh floor = named("floor");
  addPlane(floor, {-kHalf, 0.0f, kHalf}, {2.0f * kHalf, 0.0f, 0.0f}, {0.0f, 0.0f, -2.0f * kHalf},
           80, 80);
  b.drawStatic(std::move(floor), material("floor_stone", {0.46f, 0.45f, 0.43f, 1}, 0.0f, 0.6f));

  // Two thick walls that meet without overlapping, so no coplanar faces can fight.
  Mesh walls = named("walls");
  const float hw = kWallThickness * 0.5f;
  addBox(walls, {0.0f, kWallHeight * 0.5f, -kHalf - hw},
         {kHalf + kWallThickness, kWallHeight * 0.5f, hw});
  addBox(walls, {-kHalf - hw, kWallHeight * 0.5f, 0.0f}, {hw, kWallHeight * 0.5f, kHalf});
  b.drawStatic(std::move(walls), material("wall_plaster", {0.74f, 0.67f, 0.57f, 1}, 0.0f, 0.85f));

  // One column mesh and one arch mesh, placed by draw transforms so the renderer's
  // per-draw transforms are exercised.
  Mesh column = named("fluted_column");
  addFlutedColumn(column, glm::vec3(0.0f), kColumnRadius, kColumnHeight, 24, 6, 16, 0.08f);
  const uint32_t columnMesh = b.add(std::move(column));
  const uint32_t marble = b.add(material("column_marble", {0.86f, 0.85f, 0.81f, 1}, 0.0f, 0.35f));
  for (float station : kColumnStations) {
    b.draw(columnMesh, marble, translate({station, 0.0f, kColonnadeLine}));
    b.draw(columnMesh, marble, translate({kColonnadeLine, 0.0f, station}));
  }

  // The arch ring's mid radius is half the column spacing, so its feet sit on the capitals.
  const float spacing = kColumnStations[1] - kColumnStations[0];
  constexpr float kArchThickness = 0.4f;
  Mesh arch = named("arch");
  addArch(arch, glm::vec3(0.0f), spacing - kArchThickness, kArchThickness, 0.8f, 64);
  const uint32_t archMesh = b.add(std::move(arch));
  const uint32_t archStone = b.add(material("arch_stone", {0.68f, 0.6f, 0.5f, 1}, 0.0f, 0.7f));
  for (int i : {0, 1, 2}) {  // every bay of the back row
    const float mid = 0.5f * (kColumnStations[i] + kColumnStations[i + 1]);
    b.draw(archMesh, archStone, translate({mid, kColumnHeight, kColonnadeLine}));
  }
  for (int i : {0, 2}) {  // alternate bays of the left row, turned to run along z
    const float mid = 0.5f * (kColumnStations[i] + kColumnStations[i + 1]);
    b.draw(archMesh, archStone,
           translate({kColonnadeLine, kColumnHeight, mid}) * rotateY(0.5f * kPi));
  }

  // Three steps up to a raised platform in the back-right corner, with the lamp's pedestal.
  constexpr float kStepH = 0.15f;
  constexpr float kStepD = 0.35f;
  constexpr float kPlatformFront = -5.0f;
  const float platformH = 4.0f * kStepH;
  Mesh steps = named("steps_platform");
  addSteps(steps, {5.5f, 0.0f, kPlatformFront + 3.0f * kStepD}, 3, 3.5f, kStepH, kStepD);
  addBox(steps, {7.5f, platformH * 0.5f, 0.5f * (kPlatformFront - kHalf)},
         {2.5f, platformH * 0.5f, 0.5f * (kHalf + kPlatformFront)});
  addBox(steps, {7.5f, platformH + 0.4f, -7.5f}, {0.25f, 0.4f, 0.25f});
  b.drawStatic(std::move(steps), material("steps_stone", {0.55f, 0.53f, 0.5f, 1}, 0.0f, 0.7f));
}

void buildProps(CourtyardBuilder& b) {
  // Boxes resting on the floor and on each other: contact creases for AO.
  Mesh crates = named("crates");
  addBox(crates, {-5.5f, 0.5f, 6.5f}, glm::vec3(0.5f));
  size_t first = crates.vertices.size();
  addBox(crates, glm::vec3(0.0f), glm::vec3(0.3f));
  transformVertices(crates, first, translate({-5.4f, 1.3f, 6.6f}) * rotateY(0.35f));
  first = crates.vertices.size();
  addBox(crates, glm::vec3(0.0f), {0.7f, 0.35f, 0.4f});
  transformVertices(crates, first, translate({-4.0f, 0.35f, 7.5f}) * rotateY(-0.2f));
  b.drawStatic(std::move(crates), material("crate_terracotta", {0.62f, 0.25f, 0.14f, 1}, 0, 0.5f));

  Mesh blocks = named("blocks");
  addBox(blocks, {-7.2f, 1.0f, 7.8f}, {0.4f, 1.0f, 0.4f});
  addBox(blocks, {-1.5f, 0.25f, -6.2f}, {0.6f, 0.25f, 0.35f});
  addBox(blocks, {2.8f, 0.4f, -5.8f}, glm::vec3(0.4f));   // seen through the grille
  addBox(blocks, {-9.4f, 0.3f, -9.4f}, glm::vec3(0.3f));  // tucked into the wall corner
  b.drawStatic(std::move(blocks), material("slate_blocks", {0.2f, 0.24f, 0.3f, 1}, 0.0f, 0.45f));

  // Its underside is 1 m above the floor: SSAO must not darken the floor beneath it.
  Mesh floating = named("floating_box");
  addBox(floating, glm::vec3(0.0f), {0.45f, 0.4f, 0.45f});
  b.draw(b.add(std::move(floating)),
         b.add(material("floating_green", {0.2f, 0.55f, 0.25f, 1}, 0.0f, 0.45f)),
         translate({6.0f, 1.4f, 2.2f}) * rotateY(0.6f));

  // Two rows of eight spheres sweeping roughness 0 -> 1: dielectric in front (+z), gold behind.
  constexpr float kSphereRadius = 0.4f;
  Mesh sphere = named("sphere");
  addUvSphere(sphere, glm::vec3(0.0f), kSphereRadius, 32, 64);
  const uint32_t sphereMesh = b.add(std::move(sphere));
  for (int row = 0; row < 2; ++row) {
    const bool metal = row == 1;
    for (int i = 0; i < 8; ++i) {
      const float roughness = float(i) / 7.0f;
      char name[48];
      std::snprintf(name, sizeof name, "%s_r%.2f", metal ? "gold" : "dielectric", roughness);
      const glm::vec4 base =
          metal ? glm::vec4(1.0f, 0.78f, 0.34f, 1) : glm::vec4(0.9f, 0.9f, 0.88f, 1);
      b.draw(sphereMesh, b.add(material(name, base, metal ? 1.0f : 0.0f, roughness)),
             translate({-3.5f + float(i), kSphereRadius, metal ? 1.2f : 2.8f}));
    }
  }

  // The lamp on the platform's pedestal: emissive, and otherwise an ordinary surface.
  Mesh lamp = named("lamp");
  addUvSphere(lamp, glm::vec3(0.0f), 0.25f, 16, 32);
  Material glow = material("lamp_emissive", {1.0f, 0.85f, 0.6f, 1}, 0.0f, 0.4f);
  const glm::vec3 emission(4.0f, 2.0f, 0.8f);
  glow.emissiveFactor = glm::normalize(emission);
  glow.emissiveStrength = glm::length(emission);
  b.draw(b.add(std::move(lamp)), b.add(std::move(glow)), translate({7.5f, 1.65f, -7.5f}));
}

void buildCutoutAndGlass(Scene& s, CourtyardBuilder& b) {
  s.textures.push_back(grilleTexture());
  Mesh grille = named("grille");
  addQuad(grille, {1.5f, 0.0f, -3.0f}, {2.5f, 0.0f, 0.0f}, {0.0f, 2.5f, 0.0f});
  Material iron = material("grille_iron", glm::vec4(1.0f), 0.0f, 0.5f);
  iron.alphaMode = AlphaMode::Mask;
  iron.alphaCutoff = 0.5f;
  iron.doubleSided = true;  // a single sheet, seen from both sides
  iron.baseColorTexture = static_cast<int32_t>(s.textures.size() - 1);
  b.draw(b.add(std::move(grille)), b.add(std::move(iron)));

  Mesh pane = named("glass_pane");
  addQuad(pane, {-1.0f, 0.0f, 0.0f}, {2.0f, 0.0f, 0.0f}, {0.0f, 2.2f, 0.0f});
  const uint32_t paneMesh = b.add(std::move(pane));
  auto glass = [](const char* name, glm::vec3 tint) {
    Material m = material(name, glm::vec4(tint, 0.35f), 0.0f, 0.05f);
    m.alphaMode = AlphaMode::Blend;
    m.doubleSided = true;
    return m;
  };
  b.draw(paneMesh, b.add(glass("glass_blue", {0.55f, 0.75f, 1.0f})), translate({-3.5f, 0, 5.0f}));
  b.draw(paneMesh, b.add(glass("glass_green", {0.6f, 1.0f, 0.7f})),
         translate({5.0f, 0.0f, 5.5f}) * rotateY(-0.5f));
}

// "glass": transmitting objects in front of the dielectric spheres (docs/transmission.md) - a
// clear block (a closed box of ior 1.5, 0.3 m deep), a solid glass sphere (its diameter as
// thickness), a pale-blue tinted slab that absorbs, and a frosted thin pane (rough, no volume).
void buildTransmission(CourtyardBuilder& b) {
  auto clear = [](const char* name, glm::vec3 tint, float roughness, float thickness) {
    Material m = material(name, glm::vec4(tint, 1.0f), 0.0f, roughness);
    m.transmission = 1.0f;
    m.ior = 1.5f;
    m.thickness = thickness;
    return m;
  };
  Mesh block = named("glass_block");
  addBox(block, glm::vec3(0.0f), {0.4f, 0.45f, 0.15f});
  b.draw(b.add(std::move(block)), b.add(clear("glass_clear", glm::vec3(1.0f), 0.0f, 0.3f)),
         translate({-2.3f, 0.45f, 4.3f}) * rotateY(0.5f));
  Mesh ball = named("glass_ball");
  addUvSphere(ball, glm::vec3(0.0f), 0.42f, 32, 64);
  b.draw(b.add(std::move(ball)), b.add(clear("glass_ball", glm::vec3(1.0f), 0.0f, 0.84f)),
         translate({-0.5f, 0.42f, 4.4f}));
  Mesh slab = named("glass_slab");
  addBox(slab, glm::vec3(0.0f), {0.35f, 0.5f, 0.1f});
  Material tinted = clear("glass_tinted", glm::vec3(1.0f), 0.02f, 0.2f);
  tinted.attenuationColor = {0.45f, 0.7f, 0.95f};
  tinted.attenuationDistance = 0.25f;
  b.draw(b.add(std::move(slab)), b.add(std::move(tinted)),
         translate({1.3f, 0.5f, 4.3f}) * rotateY(-0.35f));
  Mesh pane = named("frosted_pane");
  addQuad(pane, {-0.45f, 0.0f, 0.0f}, {0.9f, 0.0f, 0.0f}, {0.0f, 1.3f, 0.0f});
  Material frosted = clear("glass_frosted", glm::vec3(0.95f), 0.35f, 0.0f);
  frosted.doubleSided = true;
  b.draw(b.add(std::move(pane)), b.add(std::move(frosted)),
         translate({2.9f, 0.0f, 4.2f}) * rotateY(-0.2f));
}

void buildLights(Scene& s, const DemoOptions& options) {
  Light sun;
  sun.type = LightType::Directional;
  sun.direction = glm::normalize(glm::vec3(-0.4f, -1.0f, -0.3f));
  sun.color = {1.0f, 0.95f, 0.85f};
  sun.intensity = 1.5f;
  s.lights.push_back(sun);

  // The courtyard's total light stays about the same for any light count: with N lights
  // each one's range shrinks as sqrt(64 / N) (so the light-tile overlap per light falls
  // like a real scene's many small lights) and its intensity as 64 / N. At the default 64
  // lights: 2-8 cd, 4-8 m.
  const float n = float(std::max(options.lights, 1u));
  const float rangeScale = std::clamp(std::sqrt(64.0f / n), 0.08f, 1.5f);
  const float intensityScale = rangeScale * rangeScale;
  Pcg32 rng(options.seed);
  for (uint32_t i = 0; i < options.lights; ++i) {
    Light l;
    l.type = LightType::Point;
    // Separate statements fix the order of the draws (argument order is unspecified).
    const float x = rng.uniform(-kHalf + 0.5f, kHalf - 0.5f);
    const float y = rng.uniform(0.3f, 4.0f);
    const float z = rng.uniform(-kHalf + 0.5f, kHalf - 0.5f);
    l.position = {x, y, z};
    const float hue = rng.uniform(0.0f, 1.0f);
    const float saturation = rng.uniform(0.7f, 1.0f);
    l.color = hsvToRgb(hue, saturation, 1.0f);
    l.intensity = rng.uniform(2.0f, 8.0f) * intensityScale;
    l.range = rng.uniform(4.0f, 8.0f) * rangeScale;
    s.lights.push_back(l);
  }
}

Scene courtyard(const DemoOptions& options, bool glass = false) {
  Scene s;
  s.name = glass ? "glass" : "courtyard";
  CourtyardBuilder b(s);
  buildArchitecture(b);
  buildProps(b);
  buildCutoutAndGlass(s, b);
  if (glass) buildTransmission(b);
  buildLights(s, options);
  if (glass) {
    // First, so it is the scene's camera: the glass objects against the spheres behind.
    Camera close =
        Camera::lookAt({0.6f, 1.5f, 8.0f}, {0.2f, 0.5f, 3.2f}, {0, 1, 0}, 0.8f, 0.05f, 0.0f);
    close.name = "glass";
    s.cameras.push_back(close);
  }

  Camera overview =
      Camera::lookAt({11.0f, 7.5f, 13.0f}, {-2.0f, 1.0f, -3.0f}, {0, 1, 0}, 0.8f, 0.05f, 0.0f);
  overview.name = "overview";
  s.cameras.push_back(overview);
  // High enough that the gold row shows above the dielectric row in front of it.
  Camera spheres =
      Camera::lookAt({0.0f, 4.0f, 8.2f}, {0.0f, 0.3f, 2.0f}, {0, 1, 0}, 0.8f, 0.05f, 0.0f);
  spheres.name = "spheres";
  s.cameras.push_back(spheres);

  s.validate();
  return s;
}

// "crowd": `objects` boxes of one shared mesh, each its own draw, on a square grid over a
// ground plane, lit by a sun and `lights` point lights: the scene for moving many draws
// (hosts move the boxes; docs/embedding.md), where a frame's cost is its draw count.
Scene crowd(const DemoOptions& options) {
  Scene s;
  s.name = "crowd";
  Mesh ground;
  ground.name = "ground";
  const uint32_t side = uint32_t(std::ceil(std::sqrt(double(std::max(options.objects, 1u)))));
  const float half = float(side) + 1.0f;
  scene::addPlane(ground, {-half, 0.0f, half}, {2 * half, 0, 0}, {0, 0, -2 * half}, 1, 1);
  Mesh box;
  box.name = "box";
  scene::addBox(box, {0.0f, 0.4f, 0.0f}, {0.4f, 0.4f, 0.4f});
  s.meshes = {ground, box};
  Material floor;
  floor.name = "floor";
  floor.baseColorFactor = {0.55f, 0.55f, 0.5f, 1.0f};
  floor.roughness = 0.3f;
  s.materials.push_back(floor);
  const glm::vec3 tints[] = {{0.8f, 0.2f, 0.15f}, {0.2f, 0.6f, 0.8f}, {0.9f, 0.75f, 0.2f}};
  for (int i = 0; i < 3; ++i) {
    Material m;
    m.name = "box" + std::to_string(i);
    m.baseColorFactor = glm::vec4(tints[i], 1.0f);
    m.roughness = 0.35f + 0.2f * float(i);
    m.metallic = i == 2 ? 1.0f : 0.0f;
    s.materials.push_back(m);
  }
  s.draws.push_back({0, 0, glm::mat4(1.0f)});
  for (uint32_t i = 0; i < options.objects; ++i) {
    const float x = 2.0f * float(i % side) - float(side - 1);
    const float z = 2.0f * float(i / side) - float(side - 1);
    glm::mat4 t(1.0f);
    t[3] = glm::vec4(x, 0.0f, z, 1.0f);
    s.draws.push_back({1, 1 + i % 3, t});
  }
  Light sun;
  sun.type = LightType::Directional;
  sun.direction = glm::normalize(glm::vec3(-0.4f, -1.0f, -0.3f));
  sun.intensity = 2.0f;
  s.lights.push_back(sun);
  Pcg32 rng(options.seed);
  for (uint32_t i = 0; i < options.lights; ++i) {
    Light l;
    l.position = {rng.uniform(-half, half), rng.uniform(0.5f, 2.0f), rng.uniform(-half, half)};
    l.color = hsvToRgb(rng.uniform(0.0f, 1.0f), 0.8f, 1.0f);
    l.intensity = rng.uniform(2.0f, 6.0f);
    l.range = 4.0f;
    s.lights.push_back(l);
  }
  Camera c = Camera::lookAt({0.0f, 0.6f * half + 2.0f, 1.1f * half + 2.0f}, {0.0f, 0.0f, 0.0f},
                            {0, 1, 0}, 0.8f, 0.05f, 0.0f);
  c.name = "overview";
  s.cameras.push_back(c);
  s.validate();
  return s;
}

// "lights": the many-small-lights scene of the light-count benchmark (docs/benchmarks.md):
// 121 unit cubes on an 11 x 11 grid (2 m apart) on a floor, lit by `lights` coloured point
// lights of range 2 m and nothing else, each circling its own spot between the cubes (radius
// 0.4 m, one turn per 4 s, its own phase) through a glTF-style animation, so `--time T` and
// frame loops move them in a fixed pattern. Range and intensity do not shrink with the
// count: more lights is more light, as in a scene that adds lamps.
Scene manyLights(const DemoOptions& options) {
  Scene s;
  s.name = "lights";
  Mesh ground;
  ground.name = "floor";
  scene::addPlane(ground, {-12.0f, 0.0f, 12.0f}, {24.0f, 0, 0}, {0, 0, -24.0f}, 1, 1);
  Mesh cube;
  cube.name = "cube";
  scene::addBox(cube, {0.0f, 0.5f, 0.0f}, glm::vec3(0.5f));
  s.meshes = {ground, cube};
  s.materials.push_back(material("floor", {0.5f, 0.5f, 0.48f, 1}, 0.0f, 0.6f));
  s.materials.push_back(material("cube", {0.75f, 0.72f, 0.68f, 1}, 0.0f, 0.5f));
  s.draws.push_back({0, 0, glm::mat4(1.0f)});
  for (int i = 0; i < 11; ++i)
    for (int j = 0; j < 11; ++j)
      s.draws.push_back({1, 1, translate({-10.0f + 2.0f * float(i), 0.0f, -10.0f + 2.0f * float(j)})});
  Pcg32 rng(options.seed);
  Animation orbit;
  orbit.name = "orbit";
  constexpr int kKeys = 9;  // a circle in 8 linear segments
  constexpr float kPeriod = 4.0f, kRadius = 0.4f;
  for (uint32_t i = 0; i < options.lights; ++i) {
    // Between the cubes: on the grid's mid-lines, at a random height.
    const float cx = -11.0f + 2.0f * float(rng.next() % 12u);
    const float cz = -11.0f + 2.0f * float(rng.next() % 12u);
    const float cy = rng.uniform(0.3f, 1.6f);
    const float phase = rng.uniform(0.0f, 1.0f);
    Light l;
    l.type = LightType::Point;
    l.position = {cx, cy, cz};
    l.color = hsvToRgb(rng.uniform(0.0f, 1.0f), rng.uniform(0.6f, 1.0f), 1.0f);
    l.intensity = rng.uniform(1.0f, 3.0f);
    l.range = 2.0f;
    s.lights.push_back(l);
    Node n;
    n.name = "light" + std::to_string(i);
    n.translation = l.position;
    n.lights = {uint32_t(s.lights.size() - 1)};
    s.nodes.push_back(n);
    AnimationChannel c;
    c.node = uint32_t(s.nodes.size() - 1);
    c.path = AnimationPath::Translation;
    c.interpolation = Interpolation::Linear;
    for (int k = 0; k < kKeys; ++k) {
      const float a = 6.2831853f * (phase + float(k) / float(kKeys - 1));
      c.times.push_back(kPeriod * float(k) / float(kKeys - 1));
      c.values.push_back({cx + kRadius * std::cos(a), cy, cz + kRadius * std::sin(a), 0.0f});
    }
    orbit.channels.push_back(std::move(c));
  }
  if (!orbit.channels.empty()) s.animations.push_back(std::move(orbit));
  Camera c = Camera::lookAt({0.0f, 9.0f, 15.0f}, {0.0f, 0.0f, 0.5f}, {0, 1, 0}, 0.8f, 0.05f, 0.0f);
  c.name = "overview";
  s.cameras.push_back(c);
  s.validate();
  return s;
}

}  // namespace

Scene Scene::demo(std::string_view name, const DemoOptions& options) {
  // The same bound as a loaded file's (LoadBudget::lights): 2^32 lights were 3.6 GB.
  if (options.lights > LoadBudget{}.lights) {
    throw Error("demo scene: " + std::to_string(options.lights) + " lights, more than " +
                std::to_string(LoadBudget{}.lights));
  }
  if (options.objects > kMaxCrowd)
    throw Error("demo scene: " + std::to_string(options.objects) + " objects, more than " +
                std::to_string(kMaxCrowd));
  if (name == "courtyard") return courtyard(options);
  if (name == "crowd") return crowd(options);
  if (name == "glass") return courtyard(options, true);
  if (name == "lights") return manyLights(options);
  throw Error("unknown demo scene '" + std::string(name) +
              "' (known: courtyard, crowd, glass, lights)");
}

std::vector<std::string> Scene::demoNames() {
  return {"courtyard", "crowd", "glass", "lights"};
}

}  // namespace gloam
