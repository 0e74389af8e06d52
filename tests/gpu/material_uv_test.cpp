// The G-buffer's texture coordinates (issue 15): a KHR_texture_transform (offset, rotation,
// scale, TEXCOORD_1 override) and COLOR_0, rendered on a quad facing the camera and compared
// with the analytic UV and colour of every pixel centre.
#include <cmath>

#include "frame/readback.h"
#include "gpu_fixture.h"

using namespace gloam;
using gloam::test::GpuTest;

namespace {

constexpr uint32_t kW = 160, kH = 90;
constexpr float kYfov = 0.8f, kZ = -2.0f;
constexpr float kX0 = -1.0f, kX1 = 1.0f, kY0 = -0.5f, kY1 = 0.5f;
constexpr uint32_t kTexels = 8;

// Texel (i, j) holds R = (32 i + 16)/255, G = (32 j + 16)/255 (linear): its own address, far
// enough apart (32 codes) that the G-buffer's 8-bit sRGB round trip cannot confuse two.
Texture addressTexture() {
  Texture t;
  t.name = "address";
  t.width = t.height = kTexels;
  t.srgb = false;
  t.magNearest = t.minNearest = true;
  t.rgba.resize(kTexels * kTexels * 4);
  for (uint32_t j = 0; j < kTexels; ++j)
    for (uint32_t i = 0; i < kTexels; ++i) {
      uint8_t* p = &t.rgba[(j * kTexels + i) * 4];
      p[0] = uint8_t(32 * i + 16);
      p[1] = uint8_t(32 * j + 16);
      p[2] = 0;
      p[3] = 255;
    }
  t.range = measureRange(t);
  return t;
}

Camera camera() {
  Camera c;
  c.yfov = kYfov;
  c.zNear = 0.1f;
  return c;  // at the origin, looking down -Z
}

// The quad's (u, v) at a pixel centre: the ray through it meets the plane z = kZ, where the
// quad's UVs are affine (u along +x, v against +y, as gpu_fixture's quadScene).
bool quadUv(uint32_t x, uint32_t y, glm::dvec2& uv) {
  const double th = std::tan(kYfov / 2.0), aspect = double(kW) / kH;
  const double px = ((x + 0.5) / kW * 2.0 - 1.0) * th * aspect * -kZ;
  const double py = (1.0 - (y + 0.5) / kH * 2.0) * th * -kZ;
  uv = {(px - kX0) / (kX1 - kX0), (kY1 - py) / (kY1 - kY0)};
  return uv.x > 0.0 && uv.x < 1.0 && uv.y > 0.0 && uv.y < 1.0;
}

Frame render(const std::shared_ptr<Context>& ctx, const Scene& s) {
  Settings st;
  st.width = kW;
  st.height = kH;
  st.aovs = AovSet::of({Aov::Beauty, Aov::Albedo, Aov::Depth});
  Renderer r(ctx, st);
  return r.render(s, camera());
}

}  // namespace

TEST_F(GpuTest, TextureTransformSamplesTheAnalyticUv) {
  Material m;
  m.name = "transformed";
  m.baseColorTexture = 0;
  TextureTransform& t = m.uvTransforms[size_t(TextureSlot::BaseColor)];
  t.offset = {0.25f, -0.5f};
  t.rotation = 0.5f;
  t.scale = {2.0f, 1.5f};
  t.texCoord = 1;
  Scene s = gloam::test::quadScene(kX0, kX1, kY0, kY1, kZ, m);
  // TEXCOORD_1 carries the quad's UVs; TEXCOORD_0 is a constant that would sample one texel.
  for (Vertex& v : s.meshes[0].vertices) {
    v.uv1 = v.uv;
    v.uv = {0.99f, 0.99f};
  }
  s.textures.push_back(addressTexture());
  const Frame f = render(ctx, s);
  const ImageData* albedo = f.find(Aov::Albedo);
  ASSERT_TRUE(albedo);

  // KHR_texture_transform: uv' = offset + R x S x uv with R = ((c, s), (-s, c)) as rows (the
  // spec's example: offset (0, 1), rotation 90 deg and scale 0.5 pick the lower left
  // quadrant), sampled with REPEAT and nearest filtering.
  const double c = std::cos(double(t.rotation)), sn = std::sin(double(t.rotation));
  uint32_t checked = 0, wrong = 0;
  std::string first;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x) {
      glm::dvec2 uv;
      if (!quadUv(x, y, uv)) continue;
      const glm::dvec2 s2 = uv * glm::dvec2(t.scale);
      const glm::dvec2 tuv =
          glm::dvec2(c * s2.x + sn * s2.y, -sn * s2.x + c * s2.y) + glm::dvec2(t.offset);
      const glm::dvec2 texel = (tuv - glm::floor(tuv)) * double(kTexels);
      const glm::dvec2 frac = texel - glm::floor(texel);
      // Within 0.05 texel of a texel edge (or the quad's edge), rounding decides: skipped.
      if (frac.x < 0.05 || frac.x > 0.95 || frac.y < 0.05 || frac.y > 0.95) continue;
      if (uv.x < 0.02 || uv.x > 0.98 || uv.y < 0.02 || uv.y > 0.98) continue;
      const int i = int(texel.x), j = int(texel.y);
      const int gi = int(std::lround((albedo->at(x, y, 0) * 255.0 - 16.0) / 32.0));
      const int gj = int(std::lround((albedo->at(x, y, 1) * 255.0 - 16.0) / 32.0));
      ++checked;
      if (gi != i || gj != j) {
        if (wrong++ == 0)
          first = "pixel (" + std::to_string(x) + ", " + std::to_string(y) + "): texel (" +
                  std::to_string(gi) + ", " + std::to_string(gj) + "), expected (" +
                  std::to_string(i) + ", " + std::to_string(j) + ")";
      }
    }
  EXPECT_GT(checked, 2500u);
  EXPECT_EQ(wrong, 0u) << first;
}

TEST_F(GpuTest, VertexColoursMultiplyTheBaseColour) {
  Material m;
  m.name = "coloured";
  m.baseColorFactor = {1.0f, 0.5f, 1.0f, 1.0f};
  Scene s = gloam::test::quadScene(kX0, kX1, kY0, kY1, kZ, m);
  // COLOR_0 affine in (u, v), so both triangles interpolate it exactly: (u, 1 - v, 0.25).
  for (Vertex& v : s.meshes[0].vertices) v.color = {v.uv.x, 1.0f - v.uv.y, 0.25f, 1.0f};
  s.meshes[0].vertexColors = true;
  const Frame f = render(ctx, s);
  const ImageData* albedo = f.find(Aov::Albedo);
  ASSERT_TRUE(albedo);
  uint32_t checked = 0;
  double worst = 0.0;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x) {
      glm::dvec2 uv;
      if (!quadUv(x, y, uv) || uv.x < 0.02 || uv.x > 0.98 || uv.y < 0.02 || uv.y > 0.98) continue;
      const double want[3] = {uv.x, 0.5 * (1.0 - uv.y), 0.25};
      for (int ch = 0; ch < 3; ++ch) {
        // 8-bit sRGB storage: half a code value, in linear units at this value.
        const float enc = readback::linearToSrgb(float(want[ch]));
        const double tol =
            readback::srgbToLinear(std::min(enc + 0.5f / 255.0f, 1.0f)) - want[ch] + 2e-3;
        worst = std::max(worst, std::abs(albedo->at(x, y, ch) - want[ch]) / tol);
      }
      ++checked;
    }
  EXPECT_GT(checked, 2500u);
  EXPECT_LE(worst, 1.0) << "worst error in units of the storage tolerance";
}
