// 2,000 headless frames through one Renderer: after a warm-up, resident memory must not
// grow (bound: 4 MiB) and the number of live
// Vulkan objects made by the RAII layer must not change. Exercises every pass: culling,
// SSAO, reflections, translucency, with AOV read-back.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "gpu_fixture.h"
#include "vk/device.h"

using namespace gloam;
using gloam::test::GpuTest;

namespace {
size_t residentBytes() {
  std::ifstream statm("/proc/self/statm");
  size_t pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * size_t(sysconf(_SC_PAGESIZE));
}
}  // namespace

namespace {
struct SoakResult {
  size_t rss0, rss1;
  int64_t objects0, objects1;
};

// `warmup` frames first: llvmpipe grows its per-thread working memory for a few hundred
// frames (with LP_NUM_THREADS=2 resident memory climbs ~20 MiB before it plateaus at the
// same level the default thread setting starts at), so growth is measured after that.
SoakResult soak(const std::shared_ptr<Context>& context, int frames, int warmup) {
  // The courtyard without its heavy meshes (columns, spheres, arches): the frame stays
  // cheap enough for 2,000 of them in CI, and still has every pass (culling, SSAO,
  // reflections on the grille and panes' surroundings, translucency, alpha mask).
  Scene s = Scene::demo("courtyard", DemoOptions{16, 1});
  std::erase_if(s.draws, [&](const Draw& d) { return s.meshes[d.mesh].indices.size() > 3000; });
  s.touchGeometry();
  Settings st;
  st.width = 48;
  st.height = 27;
  st.aovs = AovSet::all();
  Renderer r(context, st);
  const Camera cam = s.cameras.at(0);
  for (int i = 0; i < warmup; ++i) r.render(s, cam);  // caches, pools, allocator, llvmpipe
  SoakResult out{residentBytes(), 0, context->device().liveObjects(), 0};
  for (int i = 0; i < frames - warmup; ++i) {
    Frame f = r.render(s, cam);
    if (f.beauty.width != st.width) ADD_FAILURE() << "frame " << i;
  }
  out.rss1 = residentBytes();
  out.objects1 = context->device().liveObjects();
  return out;
}
}  // namespace

TEST(Soak, ThousandsOfFramesDoNotGrowResidentMemory) {
  // Measured without the validation layer: layer 1.3.239 grows by about 17 KiB per frame
  // in its own bookkeeping (with it: +17 MiB over 1000 frames; without: +0.0 MiB), which
  // would hide a leak of Gloam's. The validated run below covers the API usage. Declared
  // first, so it runs before the validated fixture's context exists in this process.
  // ctest sets GLOAM_VALIDATION=1 for GPU tests; this one measures without the layer.
  const char* env = std::getenv("GLOAM_VALIDATION");
  const std::string saved = env ? env : "";
  unsetenv("GLOAM_VALIDATION");
  auto plain = Context::createHeadless(ContextOptions{});
  if (env) setenv("GLOAM_VALIDATION", saved.c_str(), 1);
  ASSERT_FALSE(plain->validationEnabled());
  const SoakResult r = soak(plain, 2000, 800);
  std::printf(
      "2000 frames (growth after 800): resident %.1f -> %.1f MiB, live Vulkan objects %lld -> "
      "%lld\n",
      r.rss0 / 1048576.0, r.rss1 / 1048576.0, static_cast<long long>(r.objects0),
      static_cast<long long>(r.objects1));
  EXPECT_EQ(r.objects1, r.objects0);
  // Noise between runs is about 1 MiB; a leak of 4 KiB per frame would add 4.7 MiB.
  EXPECT_LT(double(r.rss1) - double(r.rss0), 4.0 * 1048576.0);
}

TEST_F(GpuTest, ValidatedFramesKeepTheObjectCountFlat) {
  const SoakResult r = soak(ctx, 400, 100);
  std::printf("400 validated frames: live Vulkan objects %lld -> %lld\n",
              static_cast<long long>(r.objects0), static_cast<long long>(r.objects1));
  EXPECT_EQ(r.objects1, r.objects0);
}
