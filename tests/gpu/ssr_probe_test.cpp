// The SSR probe fallback's faces (frame/probe.cpp, shared/probe.h, docs/ssr.md): six
// 90-degree renders from one point holding the lit colour and the distance to what each texel
// sees. Checked against the analytic answer inside a room whose six walls glow in six
// colours; and the renderer keeps one probe until what it shows changes.
#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>

#include "frame/probe.h"
#include "gpu_fixture.h"
#include "shared/probe.h"

using namespace gloam;
using gloam::test::addQuad;
using gloam::test::GpuTest;

namespace {

constexpr float kHalf = 2.0f;  // the room is [-2, 2]^3

// Six inward-facing walls, wall k glowing in colour k, no lights and no ambient: each texel's
// colour is its wall's emission, whatever the shading.
const glm::vec3 kGlow[6] = {{1.0f, 0.1f, 0.1f}, {0.1f, 1.0f, 0.1f}, {0.1f, 0.1f, 1.0f},
                            {1.0f, 1.0f, 0.1f}, {0.1f, 1.0f, 1.0f}, {1.0f, 0.1f, 1.0f}};

Scene glowingRoom() {
  Scene s;
  s.name = "probe_room";
  for (const glm::vec3& g : kGlow) {
    Material m;
    m.baseColorFactor = {0.0f, 0.0f, 0.0f, 1.0f};
    m.emissiveFactor = g;
    m.doubleSided = true;
    s.materials.push_back(m);
  }
  const float h = kHalf, w = 2.0f * kHalf;
  addQuad(s, {h, -h, -h}, {0, 0, w}, {0, w, 0}, 0);   // +x
  addQuad(s, {-h, -h, -h}, {0, w, 0}, {0, 0, w}, 1);  // -x
  addQuad(s, {-h, h, -h}, {0, 0, w}, {w, 0, 0}, 2);   // +y
  addQuad(s, {-h, -h, -h}, {w, 0, 0}, {0, 0, w}, 3);  // -y
  addQuad(s, {-h, -h, h}, {w, 0, 0}, {0, w, 0}, 4);   // +z
  addQuad(s, {-h, -h, -h}, {0, w, 0}, {w, 0, 0}, 5);  // -z
  return s;
}

Settings roomSettings() {
  Settings st;
  st.width = 64;
  st.height = 36;
  st.ssao.enabled = false;
  for (int k = 0; k < 3; ++k) st.ambientSky[k] = st.ambientGround[k] = 0.0f;
  st.ssr.probeSize = 32;
  return st;
}

}  // namespace

// Every texel of every face shows the wall its direction meets (by the face basis of
// shared/probe.h) and stores the distance to it, within fp32 depth precision; texels whose
// ray meets a wall near its edge (where a pixel may cover two walls) are skipped.
TEST_F(GpuTest, SsrProbeFacesSeeTheirDirectionsAtTheirDistances) {
  const glm::vec3 at(0.5f, 0.2f, -0.3f);
  const ProbeFaces probe = renderProbe(ctx, roomSettings(), glowingRoom(), at, 0.05f);
  const uint32_t n = probe.size;
  ASSERT_EQ(n, 32u);
  ASSERT_EQ(probe.texels.size(), size_t(6) * n * n * 4);
  size_t checked = 0;
  double worstColour = 0, worstDistance = 0;
  for (uint32_t face = 0; face < 6; ++face)
    for (uint32_t y = 0; y < n; ++y)
      for (uint32_t x = 0; x < n; ++x) {
        const float sx = 2.0f * (float(x) + 0.5f) / float(n) - 1.0f;
        const float sy = 2.0f * (float(y) + 0.5f) / float(n) - 1.0f;
        const glm::vec3 f = shared::probeFaceForward(face), u = shared::probeFaceUp(face);
        const glm::vec3 d = f + sx * glm::cross(f, u) - sy * u;
        // The face the direction leaves through, and where it lands in it, round-trip.
        ASSERT_EQ(shared::probeFaceOf(d), face);
        const glm::vec2 uv = shared::probeFaceUv(d, face);
        ASSERT_NEAR(uv.x, (float(x) + 0.5f) / float(n), 1e-5f);
        ASSERT_NEAR(uv.y, (float(y) + 0.5f) / float(n), 1e-5f);
        // The nearest wall along d: axis k at +-kHalf.
        float tBest = 1e30f;
        int wall = -1;
        for (int k = 0; k < 3; ++k) {
          if (d[k] == 0.0f) continue;
          const float t = ((d[k] > 0 ? kHalf : -kHalf) - at[k]) / d[k];
          if (t > 0 && t < tBest) tBest = t, wall = 2 * k + (d[k] > 0 ? 0 : 1);
        }
        const glm::vec3 p = at + tBest * d;
        bool nearEdge = false;
        for (int k = 0; k < 3; ++k)
          if (k != wall / 2 && std::abs(p[k]) > kHalf - 0.15f) nearEdge = true;
        if (nearEdge) continue;
        ++checked;
        const float* t = probe.texels.data() + ((size_t(face) * n + y) * n + x) * 4;
        for (int c = 0; c < 3; ++c)
          worstColour = std::max(worstColour, double(std::abs(t[c] - kGlow[wall][c])));
        const double want = double(tBest) * glm::length(d);
        worstDistance = std::max(worstDistance, std::abs(t[3] - want) / want);
      }
  std::printf("%zu texels checked: colour error %.2e, relative distance error %.2e\n", checked,
              worstColour, worstDistance);
  EXPECT_GT(checked, size_t(6 * 32 * 32 / 2));
  EXPECT_LT(worstColour, 2e-3);  // fp16 HDR of an emission of 1
  EXPECT_LT(worstDistance, 1e-3);
}

// The renderer renders the probe once, where the first frame's camera stands, and keeps it while
// the camera moves; a new scene renders it again from the camera of that frame; a named position
// renders it there, and the centre placement at the drawn bounds' centre. Every frame stays validation-clean; Stats name the probe and its bytes.
TEST_F(GpuTest, SsrProbeIsRenderedOnceUntilWhatItShowsChanges) {
  Scene room = glowingRoom();
  room.materials[3].metallic = 1.0f;  // a mirror floor, so that SSR is planned
  room.materials[3].roughness = 0.0f;
  Settings st = roomSettings();
  st.ssr.fallback = SsrFallback::Probe;
  Renderer r(ctx, st);
  auto probeNote = [&]() {
    for (const std::string& note : r.lastStats().notes)
      if (note.rfind("ssr probe: ", 0) == 0) return note;
    return std::string("(none)");
  };
  const Camera first = Camera::lookAt({0, 1, 1.5f}, {0, -1, -1});
  r.render(room, first);
  const std::string a = probeNote();
  EXPECT_NE(a.find("from (0, 1, 1.5)"), std::string::npos) << a;
  EXPECT_EQ(r.lastStats().counters.at("ssr_probe_bytes"), 6.0 * 32 * 32 * 8);
  r.render(room, Camera::lookAt({0.5f, 1, 1}, {0, -1, -1}));
  EXPECT_EQ(probeNote(), a) << "the camera moved: the probe stays";
  Scene other = room;
  addQuad(other, {-0.5f, -1.9f, -0.5f}, {1, 0, 0}, {0, 0, 1}, 0);  // new geometry
  r.render(other, Camera::lookAt({0.5f, 1, 1}, {0, -1, -1}));
  EXPECT_NE(probeNote().find("from (0.5, 1, 1)"), std::string::npos) << probeNote();
  st.ssr.probeAt = ProbeAt::Position;
  st.ssr.probePosition[0] = -1.0f;
  r.setSettings(st);
  r.render(other, first);
  EXPECT_NE(probeNote().find("from (-1, 0, 0)"), std::string::npos) << probeNote();
  st.ssr.probeAt = ProbeAt::Centre;  // of the drawn bounds: the room's
  r.setSettings(st);
  r.render(other, first);
  EXPECT_NE(probeNote().find("from (0, 0, 0)"), std::string::npos) << probeNote();
  // A draw that moves (no new upload) leaves a centre probe where it was rendered, although
  // the drawn bounds' centre moves with it (the +x wall, 0.5 further out).
  const std::string centre = probeNote();
  other.draws[0].transform = glm::translate(glm::mat4(1.0f), glm::vec3(0.5f, 0.0f, 0.0f));
  r.render(other, first);
  EXPECT_EQ(probeNote(), centre) << "a moved draw must not render the probe again";
  st.ssr.fallback = SsrFallback::Sky;
  r.setSettings(st);
  r.render(other, first);
  EXPECT_EQ(probeNote(), "(none)");
  EXPECT_EQ(r.lastStats().counters.count("ssr_probe_bytes"), 0u);
}

// The probe at its extremes: the smallest faces, a probe far outside the scene, one inside a
// wall, a 1x1 frame. Every reflection stays finite and every frame validation-clean.
TEST_F(GpuTest, SsrProbeAtItsExtremesStaysFinite) {
  Scene room = glowingRoom();
  room.materials[3].metallic = 1.0f;
  room.materials[3].roughness = 0.0f;
  const Camera cam = Camera::lookAt({0, 1, 1.5f}, {0, -1, -1});
  const glm::vec3 places[3] = {{1e6f, 0.0f, 0.0f}, {kHalf, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}};
  for (const glm::vec3& at : places)
    for (const uint32_t side : {1u, 64u}) {
      Settings st = roomSettings();
      st.width = side;
      st.height = side == 1 ? 1 : 36;
      st.ssr.fallback = SsrFallback::Probe;
      st.ssr.probeSize = 8;
      st.ssr.probeAt = ProbeAt::Position;
      for (int k = 0; k < 3; ++k) st.ssr.probePosition[k] = at[k];
      st.aovs = AovSet::of({Aov::Reflection});
      const Frame f = Renderer(ctx, st).render(room, cam);
      const ImageData& r = *f.find(Aov::Reflection);
      size_t reflective = 0;
      for (size_t i = 0; i < r.pixels.size(); ++i) ASSERT_TRUE(std::isfinite(r.pixels[i])) << i;
      for (size_t i = 3; i < r.pixels.size(); i += 4) reflective += r.pixels[i] > 0.0f;
      if (side > 1) {
        EXPECT_GT(reflective, 100u) << "the mirror floor reflects";
      }
    }
}
