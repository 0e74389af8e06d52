// The Embree refraction reference (engine/src/reference/refraction_reference.h): rays traced
// through real glass geometry against the engine's slab model. A box of glass seen through two
// parallel faces is exactly a slab, so the two agree there; a thin-walled pane does not bend
// anything; what lies behind the glass is classified the way screen space sees it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "gloam/frame.hpp"
#include "gloam/scene.hpp"
#include "reference/refraction_reference.h"
#include "scene/mesh_builders.h"

using namespace gloam;
using gloam::reference::RefractionClass;
using gloam::reference::RefractionTracer;
using gloam::scene::addBox;
using gloam::scene::addQuad;

namespace {

constexpr uint32_t kW = 160, kH = 90;

Material glassMaterial(float thickness, float ior = 1.5f) {
  Material m;
  m.name = "glass";
  m.metallic = 0.0f;
  m.roughness = 0.0f;
  m.transmission = 1.0f;
  m.ior = ior;
  m.thickness = thickness;
  m.doubleSided = true;
  return m;
}

// An opaque wall at z = -8 (when `wall`) and one glass mesh placed by `t`.
Scene makeScene(bool wall, Mesh glass, const Material& m, glm::mat4 t) {
  Scene s;
  s.name = "refraction";
  Material stone;
  stone.name = "stone";
  s.materials.push_back(stone);
  s.materials.push_back(m);
  if (wall) {
    Mesh w;
    w.name = "wall";
    addQuad(w, {-20, -20, -8}, {40, 0, 0}, {0, 40, 0});
    s.meshes.push_back(w);
    s.draws.push_back({uint32_t(s.meshes.size() - 1), 0, glm::mat4(1.0f)});
  }
  s.meshes.push_back(std::move(glass));
  s.draws.push_back({uint32_t(s.meshes.size() - 1), 1, t});
  s.validate();
  return s;
}

ImageData depthOf(double depth) {
  ImageData d;
  d.layer = "depth";
  d.width = kW;
  d.height = kH;
  d.channels = {"Z"};
  d.type = PixelType::Float;
  d.pixels.assign(size_t(kW) * kH, float(depth));
  return d;
}

size_t count(const reference::RefractionReference& r, RefractionClass c) {
  return size_t(std::count(r.cls.begin(), r.cls.end(), c));
}

}  // namespace

TEST(RefractionReference, GlassBoxThroughParallelFacesIsTheSlabModel) {
  Mesh box;
  box.name = "block";
  addBox(box, glm::vec3(0.0f), {1.0f, 1.0f, 0.5f});  // 1 deep
  const glm::mat4 t = glm::rotate(glm::translate(glm::mat4(1.0f), {0, 0, -3.5f}), 0.7f, {0, 1, 0});
  const Scene s = makeScene(true, box, glassMaterial(1.0f), t);
  const auto r = RefractionTracer(s).trace(Camera{}, depthOf(8.0));
  ASSERT_GT(r.transmitting, 200u);
  std::vector<double> shift;
  double bent = 0.0;
  for (size_t i = 0; i < r.cls.size(); ++i) {
    if (r.cls[i] != RefractionClass::Visible) continue;
    shift.push_back(glm::length(glm::dvec2(r.modelPixel[i] - r.truePixel[i])));
    const glm::vec2 centre(float(i % kW) + 0.5f, float(i / kW) + 0.5f);
    bent = std::max(bent, double(glm::length(r.truePixel[i] - centre)));
  }
  ASSERT_GT(shift.size(), 1000u);  // the rest leave through the side faces, or are trapped
  std::sort(shift.begin(), shift.end());
  // Most pixels enter and leave through the two big faces: there the slab is exact.
  EXPECT_LT(shift[shift.size() / 2], 0.02) << "median shift, pixels";
  EXPECT_GT(bent, 1.0) << "the block should displace the image behind it";
}

TEST(RefractionReference, ThinWalledGlassDoesNotBend) {
  Mesh pane;
  pane.name = "pane";
  addQuad(pane, {-1, -1, 0}, {2, 0, 0}, {0, 2, 0});
  const glm::mat4 t = glm::rotate(glm::translate(glm::mat4(1.0f), {0, 0, -3}), 0.6f, {0, 1, 0});
  const Scene s = makeScene(true, pane, glassMaterial(0.0f), t);
  const auto r = RefractionTracer(s).trace(Camera{}, depthOf(8.0));
  ASSERT_GT(r.transmitting, 100u);
  EXPECT_EQ(count(r, RefractionClass::Visible), r.transmitting);
  for (size_t i = 0; i < r.cls.size(); ++i) {
    if (r.cls[i] != RefractionClass::Visible) continue;
    const glm::vec2 centre(float(i % kW) + 0.5f, float(i / kW) + 0.5f);
    EXPECT_LT(glm::length(r.truePixel[i] - centre), 1e-3f);
    EXPECT_LT(glm::length(r.modelPixel[i] - centre), 1e-3f);
  }
}

TEST(RefractionReference, ClassesFollowWhatScreenSpaceCanSee) {
  Mesh pane;
  pane.name = "pane";
  addQuad(pane, {-1, -1, 0}, {2, 0, 0}, {0, 2, 0});
  const glm::mat4 t = glm::translate(glm::mat4(1.0f), {0, 0, -3});
  // No wall: every ray through the glass leaves the scene.
  const auto sky = RefractionTracer(makeScene(false, pane, glassMaterial(0.0f), t))
                       .trace(Camera{}, depthOf(0.0));
  ASSERT_GT(sky.transmitting, 100u);
  EXPECT_EQ(count(sky, RefractionClass::Miss), sky.transmitting);
  // Glass behind the wall (the depth buffer is nearer): nothing transmits.
  const glm::mat4 behind = glm::translate(glm::mat4(1.0f), {0, 0, -9});
  const auto hidden =
      RefractionTracer(makeScene(true, pane, glassMaterial(0.0f), behind)).trace(Camera{}, depthOf(8.0));
  EXPECT_EQ(hidden.transmitting, 0u);
  // A depth buffer that disagrees with where the ray lands (something nearer at that pixel).
  const auto occluded =
      RefractionTracer(makeScene(true, pane, glassMaterial(0.0f), t)).trace(Camera{}, depthOf(5.0));
  EXPECT_EQ(count(occluded, RefractionClass::Hidden), occluded.transmitting);
  // A glass block turned steeply at the right edge sends rays off the image.
  Mesh box;
  box.name = "block";
  addBox(box, glm::vec3(0.0f), {0.5f, 1.0f, 0.5f});
  size_t off = 0;
  for (float yaw : {-0.8f, 0.8f}) {
    const glm::mat4 edge =
        glm::rotate(glm::translate(glm::mat4(1.0f), {2.1f, 0, -3}), yaw, {0, 1, 0});
    off += count(RefractionTracer(makeScene(true, box, glassMaterial(1.0f), edge))
                     .trace(Camera{}, depthOf(8.0)),
                 RefractionClass::OffScreen);
  }
  EXPECT_GT(off, 0u);
}
