// gloam_host_loop: a host application's frame loop around Renderer::record, measured.
// Prints, for the demo scene at --width x --height (beauty only, balanced knobs):
//   record_cpu_us      median CPU time of one Renderer::record call (warm, steady state)
//   frame_ms           median wall time of record + submit + wait
//   objects_per_frame  Vulkan objects created per steady-state frame (vkcount interposer)
//   writes_per_frame   descriptors written per steady-state frame (vkcount interposer)
//   bytes_allocated    Stats::bytesAllocated of the record() path (no read-back buffer)
//   knob_change_ms     wall time of the first frame after ssr.maxIterations changed
//   knob_pipelines     pipelines created by that frame
//   resize_ms, resize_pipelines   the same after a resize to half size
// Run under LD_PRELOAD=libvkcount.so for the counts (scripts/host_loop.sh does); without it
// they print as -1. The program compiles against the current API and the one before the
// frame graph (where record() returned nothing and signalled no timeline).
#include <dlfcn.h>
#include <vulkan/vulkan.h>
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>  // steady-state frames only, under valgrind --tool=callgrind
#else
#define CALLGRIND_START_INSTRUMENTATION
#define CALLGRIND_STOP_INSTRUMENTATION
#endif
#include <gloam/gloam.hpp>

#include "host.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace {

using bench::die;
using bench::Host;
using Clock = std::chrono::steady_clock;

struct Counts {
  int64_t objects = -1, pipelines = -1, writes = -1;
};
Counts counts() {
  using Read = void (*)(uint64_t*);
  static Read read = reinterpret_cast<Read>(dlsym(RTLD_DEFAULT, "vkcount_read"));
  Counts c;
  if (!read) return c;
  uint64_t v[4];
  read(v);
  c.objects = int64_t(v[0]), c.pipelines = int64_t(v[1]), c.writes = int64_t(v[2]);
  return c;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  uint32_t w = 1280, h = 720, frames = 100;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    const uint32_t v = uint32_t(std::strtoul(argv[i + 1], nullptr, 10));
    if (a == "--width")
      w = v;
    else if (a == "--height")
      h = v;
    else if (a == "--frames")
      frames = v;
    else
      die("options: --width W --height H --frames N");
  }
  Host host;
  host.create(w, h);
  {
    auto ctx = gloam::Context::borrow(
        {host.instance, host.physical, host.device, host.queue, host.family, false});
    gloam::Scene scene = gloam::Scene::demo("courtyard");
    const gloam::Camera camera = scene.cameras.at(0);
    gloam::Settings s;
    s.width = w;
    s.height = h;
    s.aovs = gloam::AovSet::of({gloam::Aov::Beauty});
    gloam::Renderer renderer(ctx, s);
    bool first = true;
    uint32_t tw = w, th = h;

    // One frame: record (timed on the CPU), submit, wait. Returns {record us, frame ms}.
    auto frame = [&]() -> std::pair<double, double> {
      const auto t0 = Clock::now();
      CHECK(vkResetCommandBuffer(host.cmd, 0));
      VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
      CHECK(vkBeginCommandBuffer(host.cmd, &bi));
      gloam::HostTarget t;
      t.image = host.target;
      t.format = VK_FORMAT_R8G8B8A8_UNORM;
      t.width = tw, t.height = th;
      t.layoutBefore = first ? VK_IMAGE_LAYOUT_UNDEFINED : VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
      t.layoutAfter = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
      first = false;
      VkSemaphoreSubmitInfo signal{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
      const auto r0 = Clock::now();
      // A generic lambda, so the branch for the other API is discarded, not compiled.
      [&](auto& rr) {
        using Result = decltype(rr.record(host.cmd, scene, camera, t));
        if constexpr (std::is_void_v<Result>) {
          rr.record(host.cmd, scene, camera, t);
        } else {
          const auto done = rr.record(host.cmd, scene, camera, t);
          signal.semaphore = done.semaphore;
          signal.value = done.value;
          signal.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
        }
      }(renderer);
      const auto r1 = Clock::now();
      CHECK(vkEndCommandBuffer(host.cmd));
      VkCommandBufferSubmitInfo cbi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
      cbi.commandBuffer = host.cmd;
      VkSubmitInfo2 si{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
      si.commandBufferInfoCount = 1;
      si.pCommandBufferInfos = &cbi;
      si.signalSemaphoreInfoCount = signal.semaphore ? 1 : 0;
      si.pSignalSemaphoreInfos = &signal;
      CHECK(vkResetFences(host.device, 1, &host.fence));
      CHECK(vkQueueSubmit2(host.queue, 1, &si, host.fence));
      CHECK(vkWaitForFences(host.device, 1, &host.fence, VK_TRUE, UINT64_MAX));
      const auto t1 = Clock::now();
      return {std::chrono::duration<double, std::micro>(r1 - r0).count(),
              std::chrono::duration<double, std::milli>(t1 - t0).count()};
    };

    for (int i = 0; i < 5; ++i) frame();  // warm-up: upload, pipelines, first touch
    const Counts c0 = counts();
    std::vector<double> recordUs, frameMs;
    CALLGRIND_START_INSTRUMENTATION;
    for (uint32_t i = 0; i < frames; ++i) {
      auto [r, f] = frame();
      recordUs.push_back(r);
      frameMs.push_back(f);
    }
    CALLGRIND_STOP_INSTRUMENTATION;
    const Counts c1 = counts();
    const gloam::Stats steady = renderer.lastStats();
    const uint64_t bytes = steady.bytesAllocated;

    s.ssr.maxIterations = 32;  // a knob one pass specialises
    renderer.setSettings(s);
    const Counts k0 = counts();
    const double knobMs = frame().second;
    const Counts k1 = counts();
    s.width = w / 2, s.height = h / 2;  // a resize (the host target is blitted)
    renderer.setSettings(s);
    const Counts z0 = counts();
    const double resizeMs = frame().second;
    const Counts z1 = counts();

    auto per = [&](int64_t a, int64_t b) { return a < 0 ? -1.0 : double(b - a) / frames; };
    std::printf("{\"width\": %u, \"height\": %u, \"frames\": %u,\n", w, h, frames);
    std::printf(" \"record_cpu_us\": %.1f, \"frame_ms\": %.2f,\n", median(recordUs),
                median(frameMs));
    std::printf(" \"objects_per_frame\": %.2f, \"writes_per_frame\": %.2f,\n",
                per(c0.objects, c1.objects), per(c0.writes, c1.writes));
    std::printf(" \"bytes_allocated\": %llu,\n", (unsigned long long)bytes);
    std::printf(" \"knob_change_ms\": %.2f, \"knob_pipelines\": %lld,\n", knobMs,
                (long long)(k0.pipelines < 0 ? -1 : k1.pipelines - k0.pipelines));
    std::printf(" \"resize_ms\": %.2f, \"resize_pipelines\": %lld", resizeMs,
                (long long)(z0.pipelines < 0 ? -1 : z1.pipelines - z0.pipelines));
    // The frame graph's view of the memory (versions that have it).
    [&](const auto& st) {
      if constexpr (requires { st.resources; }) {
        std::printf(",\n \"transient_bytes_unaliased\": %llu, \"transient_bytes_aliased\": %llu",
                    (unsigned long long)st.transientBytesUnaliased,
                    (unsigned long long)st.transientBytesAliased);
        std::printf(",\n \"resources\": {");
        for (size_t i = 0; i < st.resources.size(); ++i)
          std::printf("%s\n   \"%s\": {\"bytes\": %llu, \"arena\": %d, \"offset\": %llu}",
                      i ? "," : "", st.resources[i].name.c_str(),
                      (unsigned long long)st.resources[i].bytes, st.resources[i].arena,
                      (unsigned long long)st.resources[i].offset);
        std::printf("}");
      }
    }(steady);
    std::printf("}\n");
  }
  host.destroy();
  return 0;
}
