// 2,000 headless frames through one Renderer: after a warm-up, resident memory must not
// grow (bound: 4 MiB) and the number of live
// Vulkan objects made by the RAII layer must not change. Exercises every pass: culling,
// SSAO, reflections, translucency, with AOV read-back.
#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <vector>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "gpu_fixture.h"
#include "shared/gpu_types.h"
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
SoakResult soak(const std::shared_ptr<Context>& context, int frames, int warmup,
                CullingMode culling = CullingMode::Bounds) {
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
  st.culling = culling;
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
// ctest sets GLOAM_VALIDATION=1 for GPU tests; a context made here with it unset has no
// validation layer (whose own bookkeeping grows per frame), and the variable is restored.
std::shared_ptr<Context> unvalidatedContext() {
  const char* env = std::getenv("GLOAM_VALIDATION");
  const std::string saved = env ? env : "";
  unsetenv("GLOAM_VALIDATION");
  auto plain = Context::createHeadless(ContextOptions{});
  if (env) setenv("GLOAM_VALIDATION", saved.c_str(), 1);
  return plain;
}
}  // namespace

TEST(Soak, ThousandsOfFramesDoNotGrowResidentMemory) {
  // Measured without the validation layer: layer 1.3.239 grows by about 17 KiB per frame
  // in its own bookkeeping (with it: +17 MiB over 1000 frames; without: +0.0 MiB), which
  // would hide a leak of Gloam's. The validated run below covers the API usage. Declared
  // first, so it runs before the validated fixture's context exists in this process.
  // ctest sets GLOAM_VALIDATION=1 for GPU tests; this one measures without the layer.
  auto plain = unvalidatedContext();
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

TEST(Soak, BoxesCullingFramesDoNotGrowResidentMemory) {
  // The mask and boxes culling shader loops over the tile's pixels between two barriers, and
  // a branch before a barrier once made lavapipe 22.3 leak per dispatch (light_culling.comp):
  // the boxes variant (a superset of the mask's code) over the same frames as above.
  auto plain = unvalidatedContext();
  ASSERT_FALSE(plain->validationEnabled());
  const SoakResult r = soak(plain, 2000, 800, CullingMode::Boxes);
  std::printf("boxes culling, 2000 frames (growth after 800): resident %.1f -> %.1f MiB\n",
              r.rss0 / 1048576.0, r.rss1 / 1048576.0);
  EXPECT_EQ(r.objects1, r.objects0);
  EXPECT_LT(double(r.rss1) - double(r.rss0), 4.0 * 1048576.0);
}

TEST_F(GpuTest, ValidatedFramesKeepTheObjectCountFlat) {
  const SoakResult r = soak(ctx, 400, 100);
  std::printf("400 validated frames: live Vulkan objects %lld -> %lld\n",
              static_cast<long long>(r.objects0), static_cast<long long>(r.objects1));
  EXPECT_EQ(r.objects1, r.objects0);
}

// 1000 draws moving every frame (the crowd, every box turned a little each frame): after a
// warm-up no growth in resident memory, live Vulkan objects or descriptor writes, no pipeline
// built, and each frame writes only the moved draws' records (the camera stays).
namespace {
// Bytes the C heap has handed out and not taken back (glibc): what a leak of Gloam's (or of
// the driver's) adds to, without the arenas' fragmentation that resident memory also counts.
size_t heapInUse() {
  const struct mallinfo2 m = mallinfo2();
  return m.uordblks + m.hblkhd;
}

struct MovingResult {
  size_t rss0 = 0, rss1 = 0, heap0 = 0, heap1 = 0;
  std::vector<size_t> heapSamples;  // every 25 frames after the warm-up: its last 5 frames' least
  int64_t objects0 = 0, objects1 = 0, writes = 0;
  uint64_t maxBytes = 0, minBytes = ~0ull;
  int pipelineFrames = 0;
};

MovingResult moving(const std::shared_ptr<Context>& context, int frames, int warmup) {
  Scene s = Scene::demo("crowd", DemoOptions{16, 1, 1000});
  Settings st;
  st.width = 64;
  st.height = 36;
  st.aovs = AovSet::of({Aov::Beauty});
  Renderer r(context, st);
  const Camera cam = s.cameras.at(0);
  const std::vector<Draw> base = s.draws;
  auto step = [&](int frame) {
    for (size_t i = 1; i < s.draws.size(); ++i) {
      const float a = 0.01f * float(frame) + 0.001f * float(i);
      glm::mat4 turn(1.0f);
      turn[0][0] = std::cos(a), turn[0][2] = -std::sin(a);
      turn[2][0] = std::sin(a), turn[2][2] = std::cos(a);
      s.draws[i].transform = base[i].transform * turn;
    }
    return r.render(s, cam);
  };
  for (int i = 0; i < warmup; ++i) step(i);
  MovingResult out;
  out.objects0 = context->device().liveObjects();
  const int64_t writes0 = context->device().descriptorWrites();
  // The smallest value over the first and the last 20 frames: llvmpipe's working memory comes
  // and goes within frames (single samples were seen 36 MiB above their neighbours); a leak
  // raises the smallest value too.
  out.rss0 = out.heap0 = SIZE_MAX;
  out.rss1 = out.heap1 = SIZE_MAX;
  size_t windowHeap = SIZE_MAX;
  for (int i = warmup; i < frames; ++i) {
    const Frame f = step(i);
    if (i < warmup + 20) {
      out.rss0 = std::min(out.rss0, residentBytes());
      out.heap0 = std::min(out.heap0, heapInUse());
    }
    if (i >= frames - 20) {
      out.rss1 = std::min(out.rss1, residentBytes());
      out.heap1 = std::min(out.heap1, heapInUse());
    }
    // One sample per 25 frames: the smallest of its last 5 (a single frame's value can sit a
    // transient 14-36 MiB of llvmpipe's above its neighbours; CI once saw that in most
    // samples, a median step of 14 MiB with no growth in all). A per-frame leak raises the
    // smallest value of every window.
    const int phase = (i - warmup) % 25;
    if (phase == 20) windowHeap = SIZE_MAX;
    if (phase >= 20) windowHeap = std::min(windowHeap, heapInUse());
    if (phase == 24) out.heapSamples.push_back(windowHeap);
    out.maxBytes = std::max<uint64_t>(out.maxBytes, f.stats.bytesUploaded);
    out.minBytes = std::min<uint64_t>(out.minBytes, f.stats.bytesUploaded);
    if (!f.stats.pipelinesBuilt.empty()) ++out.pipelineFrames;
    if (std::getenv("GLOAM_SOAK_TRACE") && i % 50 == 0)
      std::printf("frame %d: resident %.1f MiB, heap in use %.1f MiB\n", i,
                  residentBytes() / 1048576.0, heapInUse() / 1048576.0);
  }
  out.objects1 = context->device().liveObjects();
  out.writes = context->device().descriptorWrites() - writes0;
  return out;
}

void expectFlat(const MovingResult& m, const char* what) {
  std::printf("%s: resident %.1f -> %.1f MiB, heap in use %.1f -> %.1f MiB, objects %lld -> "
              "%lld, descriptor writes +%lld, %llu..%llu bytes uploaded per frame\n",
              what, m.rss0 / 1048576.0, m.rss1 / 1048576.0, m.heap0 / 1048576.0,
              m.heap1 / 1048576.0, static_cast<long long>(m.objects0),
              static_cast<long long>(m.objects1), static_cast<long long>(m.writes),
              static_cast<unsigned long long>(m.minBytes),
              static_cast<unsigned long long>(m.maxBytes));
  EXPECT_EQ(m.objects1, m.objects0);
  EXPECT_EQ(m.writes, 0);
  EXPECT_EQ(m.pipelineFrames, 0);
  // Every frame: the 1000 boxes' instance records, nothing else.
  EXPECT_EQ(m.minBytes, 1000 * sizeof(shared::GpuInstance));
  EXPECT_EQ(m.maxBytes, 1000 * sizeof(shared::GpuInstance));
}
}  // namespace

TEST(Soak, AThousandDrawsMovingEveryFrameDoNotGrowResidentMemory) {
  // Without the validation layer, as above (its bookkeeping grows per frame).
  auto plain = unvalidatedContext();
  // Measured over the last 250 frames. Resident memory is printed, and held to a loose bound:
  // on loaded machines it grew by 30 and once 49 MiB over these frames (from a start 50 MiB
  // above a quiet run's, llvmpipe's thread arenas), while a quiet run stays flat to 0.1 MiB and
  // the heap in use stays flat in all; the heap is what a leak of Gloam's would grow.
  const MovingResult m = moving(plain, 500, 250);
  expectFlat(m, "500 frames of 1000 moving draws (growth after 250)");
  // A leak of one staged step (176 KB) per frame would add 43 MiB to both, 4.3 MiB in every
  // 25 frames. A leak grows the heap in every interval; once, in a CI run beside other tests,
  // the heap instead stepped up by 14 MiB (llvmpipe's own allocations, not reproduced alone or
  // under a CPU hog, where it stays flat to 0.1 MiB). So the bound is on the median growth per
  // 25 frames, which a step in one interval does not move and a per-frame leak does; each
  // sample is the least heap of its interval's last 5 frames, so transient spikes within a
  // frame do not move it either (a CI run of 2026-12-25 saw a median step of 14 MiB from
  // single-frame samples, with 0.0 MiB of growth in all).
  std::vector<double> steps;
  for (size_t k = 1; k < m.heapSamples.size(); ++k)
    steps.push_back(double(m.heapSamples[k]) - double(m.heapSamples[k - 1]));
  ASSERT_GE(steps.size(), 8u);
  std::sort(steps.begin(), steps.end());
  const double median = steps[steps.size() / 2];
  std::printf("heap growth per 25 frames: median %.3f MiB, total %.1f MiB\n", median / 1048576.0,
              (double(m.heap1) - double(m.heap0)) / 1048576.0);
  EXPECT_LT(median, 0.2 * 1048576.0);
  EXPECT_LT(double(m.heap1) - double(m.heap0), 24.0 * 1048576.0);
  // Resident memory only catches a gross leak: a new-user clone's suite, run beside a CI run
  // and a benchmark on 2 cores, saw it grow 49 MiB over these frames while the heap in use
  // grew 0.4 MiB in all (0.002 MiB per 25 frames): llvmpipe's thread arenas under load. A leak
  // of 0.5 MiB a frame, 125 MiB here, still fails.
  EXPECT_LT(double(m.rss1) - double(m.rss0), 112.0 * 1048576.0);
}

TEST_F(GpuTest, AThousandDrawsMovingUnderValidationKeepObjectsAndWritesFlat) {
  expectFlat(moving(ctx, 120, 20), "120 validated frames of 1000 moving draws");
}
