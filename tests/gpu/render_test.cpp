// The whole frame on the demo scene at small sizes: every planned AOV present and finite,
// the EXR round trip, determinism, odd and tiny sizes, and the accuracy setting.
#include <cmath>
#include <filesystem>

#include "gpu_fixture.h"

using namespace gloam;
using gloam::test::GpuTest;
using gloam::test::outputPath;

namespace {
void expectFinite(const ImageData& img, const std::string& what) {
  size_t bad = 0;
  for (float v : img.pixels) bad += !std::isfinite(v);
  EXPECT_EQ(bad, 0u) << what << ": non-finite values";
}
}  // namespace

TEST_F(GpuTest, CourtyardFrameHasEveryPlannedAovAndWritesExr) {
  Scene scene = Scene::demo("courtyard");
  Settings st;
  st.width = 160;
  st.height = 90;
  st.aovs = AovSet::all();
  Renderer r(ctx, st);
  Frame f = r.render(scene, scene.cameras.at(0));
  expectFinite(f.beauty, "beauty");
  for (Aov a :
       {Aov::Albedo, Aov::Normal, Aov::Depth, Aov::Roughness, Aov::Metallic, Aov::Emissive}) {
    const ImageData* img = f.find(a);
    ASSERT_NE(img, nullptr) << toString(a);
    expectFinite(*img, std::string(toString(a)));
  }
  // The overview camera sees mostly geometry, some sky.
  size_t drawn = 0;
  const ImageData* depth = f.find(Aov::Depth);
  for (float d : depth->pixels) drawn += d > 0.0f;
  EXPECT_GT(drawn, depth->pixels.size() / 2);
  EXPECT_LT(drawn, depth->pixels.size());
  // Normals are unit length where something was drawn.
  const ImageData* n = f.find(Aov::Normal);
  for (size_t i = 0; i < depth->pixels.size(); ++i) {
    if (depth->pixels[i] <= 0.0f) continue;
    float len = std::sqrt(n->pixels[i * 3] * n->pixels[i * 3] +
                          n->pixels[i * 3 + 1] * n->pixels[i * 3 + 1] +
                          n->pixels[i * 3 + 2] * n->pixels[i * 3 + 2]);
    ASSERT_NEAR(len, 1.0f, 1e-3f);
  }
  // The emissive AOV adds the copy of the HDR target after the G-buffer pass.
  const std::vector<std::string> expected{
      "gbuffer", "emissive_copy", "depth_pyramid", "light_culling", "ssao",   "ssao_blur",
      "shading", "reflections",   "composite",     "translucent",   "tonemap"};
  EXPECT_EQ(f.stats.plannedPasses, expected);
  // Every planned pass is timed, in order, and so is the read-back, once (its copies run as
  // soon as their images are final, between other passes); nothing was culled.
  std::vector<std::string> timed;
  size_t readbacks = 0;
  for (const PassTiming& t : f.stats.passes) {
    if (t.name == "readback")
      ++readbacks;
    else
      timed.push_back(t.name);
  }
  EXPECT_EQ(timed, expected);
  EXPECT_EQ(readbacks, 1u);
  EXPECT_TRUE(f.stats.culledPasses.empty());
  // Timings are reported, never compared: no test asserts on measured time (README).
  for (const PassTiming& t : f.stats.passes) EXPECT_TRUE(std::isfinite(t.ms) && t.ms >= 0.0);
  EXPECT_GT(f.stats.bytesAllocated, uint64_t(160 * 90 * 24));
  EXPECT_EQ(f.stats.drawsSkipped, 0u);  // the translucent panes are drawn

  const std::string path = outputPath("courtyard_160x90.exr");
  writeExr(path, f, AovSet::all());
  writePng(outputPath("courtyard_160x90.png"), f.width, f.height, f.ldrRgba8);
  ExrImage e = readExr(path);
  EXPECT_EQ(e.width, 160u);
  for (const char* ch : {"R", "G", "B", "A", "albedo.R", "normal.X", "depth.Z", "roughness.Y",
                         "metallic.Y", "emissive.R"})
    EXPECT_TRUE(e.has(ch)) << ch;
  EXPECT_EQ(e.channels.at("depth.Z").type, PixelType::Float);
  EXPECT_EQ(e.channels.at("R").type, PixelType::Half);
  EXPECT_FLOAT_EQ(e.at("depth.Z", 80, 60), depth->at(80, 60, 0));
}

TEST_F(GpuTest, FramesAreDeterministic) {
  Scene scene = Scene::demo("courtyard");
  Settings st;
  st.width = 96;
  st.height = 54;
  Renderer r(ctx, st);
  Frame a = r.render(scene, scene.cameras.at(0));
  Frame b = r.render(scene, scene.cameras.at(0));
  EXPECT_EQ(a.beauty.pixels, b.beauty.pixels);
}

TEST_F(GpuTest, TinyAndOddSizesRender) {
  Scene scene = Scene::demo("courtyard");
  for (auto [w, h] : {std::pair{1u, 1u}, {2u, 1u}, {1u, 2u}, {17u, 9u}}) {
    Settings st;
    st.width = w;
    st.height = h;
    st.aovs = AovSet::all();
    Renderer r(ctx, st);
    Frame f = r.render(scene, scene.cameras.at(0));
    EXPECT_EQ(f.beauty.width, w);
    EXPECT_EQ(f.beauty.pixels.size(), size_t(w) * h * 4);
    expectFinite(f.beauty, "beauty " + std::to_string(w) + "x" + std::to_string(h));
  }
}

TEST_F(GpuTest, ResizingAndHdr32ReuseOneRenderer) {
  Scene scene = Scene::demo("courtyard");
  Settings st;
  st.width = 64;
  st.height = 36;
  Renderer r(ctx, st);
  Frame a = r.render(scene, scene.cameras.at(0));
  st.hdr32 = true;
  st.width = 32;
  st.height = 18;
  r.setSettings(st);
  Frame b = r.render(scene, scene.cameras.at(0));
  EXPECT_EQ(b.width, 32u);
  expectFinite(b.beauty, "hdr32");
  EXPECT_EQ(b.beauty.pixels.size(), size_t(32) * 18 * 4);
  // The RGBA32F target holds twice the bytes of RGBA16F (per resource, from the graph).
  auto hdrBytes = [](const Frame& f) {
    for (const ResourceBytes& res : f.stats.resources)
      if (res.name == "frame.hdr") return res.bytes;
    return uint64_t(0);
  };
  EXPECT_GE(hdrBytes(b), uint64_t(32) * 18 * 16);
  EXPECT_GE(hdrBytes(a), uint64_t(64) * 36 * 8);
}
