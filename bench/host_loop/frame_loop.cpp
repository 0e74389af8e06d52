// gloam_frame_loop: a host frame loop with N frames in flight around Renderer::record, and a
// scene that moves. Prints JSON for --width x --height (beauty only, balanced knobs):
//   fps              steady-state frames per second (wall time of the timed frames)
//   record_cpu_ms    median CPU time of one Renderer::record call
//   host_cpu_ms      median CPU time of the host's own frame work around it (moving the
//                    scene, recording, submitting), without the waits
//   bytes_uploaded   median Stats::bytesUploaded of the timed frames
// Options: --in-flight N (host command buffers, fences and targets, and the Renderer's frame
// slots), --scene courtyard|crowd, --objects N (crowd boxes), --move none|all|reupload (every
// draw moves each frame; "reupload" also calls touchGeometry(), as a Scene edit had to before
// moving scenes: the whole scene is uploaded again every frame), --frames N.
// Built with scripts/frame_loop.sh against an installed Gloam (docs/benchmarks.md).
#include <vulkan/vulkan.h>
#include <gloam/gloam.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "host.h"

namespace {

using bench::die;
using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

double ms(Clock::duration d) {
  return std::chrono::duration<double, std::milli>(d).count();
}

}  // namespace

int main(int argc, char** argv) {
  uint32_t w = 1280, h = 720, frames = 60, inFlight = 2, objects = 1000;
  std::string sceneName = "courtyard", move = "none";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    const uint32_t n = uint32_t(std::strtoul(v.c_str(), nullptr, 10));
    if (a == "--width") w = n;
    else if (a == "--height") h = n;
    else if (a == "--frames") frames = n;
    else if (a == "--in-flight") inFlight = n;
    else if (a == "--objects") objects = n;
    else if (a == "--scene") sceneName = v;
    else if (a == "--move") move = v;
    else
      die("options: --width W --height H --frames N --in-flight N --scene S --objects N "
          "--move none|all|reupload");
  }
  if (move != "none" && move != "all" && move != "reupload") die("--move none|all|reupload");
  bench::Host host;
  host.create(w, h);
  host.createSlots(inFlight, w, h);
  {
    auto ctx = gloam::Context::borrow(
        {host.instance, host.physical, host.device, host.queue, host.family, false});
    gloam::DemoOptions options;
    options.objects = objects;
    gloam::Scene scene = gloam::Scene::demo(sceneName, options);
    const std::vector<gloam::Draw> base = scene.draws;
    const gloam::Camera camera = scene.cameras.at(0);
    gloam::Settings s;
    s.width = w;
    s.height = h;
    s.aovs = gloam::AovSet::of({gloam::Aov::Beauty});
    gloam::RendererOptions ro;
    ro.framesInFlight = inFlight;
    gloam::Renderer renderer(ctx, s, ro);
    std::vector<bool> used(inFlight, false);
    std::vector<double> recordMs, hostMs, uploaded;

    auto frame = [&](uint32_t k, bool timed) {
      bench::Host::Slot& slot = host.slots[k % inFlight];
      CHECK(vkWaitForFences(host.device, 1, &slot.fence, VK_TRUE, UINT64_MAX));
      if (timed) uploaded.push_back(double(renderer.lastStats().bytesUploaded));
      const auto h0 = Clock::now();
      if (move != "none") {
        const float a = 0.02f * float(k);
        for (size_t i = 0; i < scene.draws.size(); ++i) {
          gloam::Draw& d = scene.draws[i];
          d.transform = base[i].transform;
          d.transform[3] += glm::vec4(0.0f, 0.05f * std::sin(a + 0.1f * float(i)), 0.0f, 0.0f);
        }
        if (move == "reupload") scene.touchGeometry();
      }
      CHECK(vkResetFences(host.device, 1, &slot.fence));
      CHECK(vkResetCommandBuffer(slot.cmd, 0));
      VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
      CHECK(vkBeginCommandBuffer(slot.cmd, &bi));
      gloam::HostTarget t;
      t.image = slot.target;
      t.format = VK_FORMAT_R8G8B8A8_UNORM;
      t.width = w, t.height = h;
      t.usage = VK_IMAGE_USAGE_TRANSFER_DST_BIT;
      t.layoutBefore = VK_IMAGE_LAYOUT_UNDEFINED;
      t.layoutAfter = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
      const auto r0 = Clock::now();
      const gloam::FrameSignal done = renderer.record(slot.cmd, scene, camera, t);
      const auto r1 = Clock::now();
      CHECK(vkEndCommandBuffer(slot.cmd));
      VkSemaphoreSubmitInfo signal{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
      signal.semaphore = done.semaphore;
      signal.value = done.value;
      signal.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
      VkCommandBufferSubmitInfo cbi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
      cbi.commandBuffer = slot.cmd;
      VkSubmitInfo2 si{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
      si.commandBufferInfoCount = 1;
      si.pCommandBufferInfos = &cbi;
      si.signalSemaphoreInfoCount = 1;
      si.pSignalSemaphoreInfos = &signal;
      CHECK(vkQueueSubmit2(host.queue, 1, &si, slot.fence));
      if (timed) {
        recordMs.push_back(ms(r1 - r0));
        hostMs.push_back(ms(Clock::now() - h0));
      }
    };

    const uint32_t warm = 2 * inFlight + 3;
    for (uint32_t k = 0; k < warm; ++k) frame(k, false);
    const auto t0 = Clock::now();
    for (uint32_t k = warm; k < warm + frames; ++k) frame(k, true);
    for (bench::Host::Slot& sl : host.slots)
      CHECK(vkWaitForFences(host.device, 1, &sl.fence, VK_TRUE, UINT64_MAX));
    const double wall = ms(Clock::now() - t0);
    std::printf(
        "{\"width\": %u, \"height\": %u, \"scene\": \"%s\", \"draws\": %zu, \"move\": \"%s\", "
        "\"in_flight\": %u, \"frames\": %u,\n \"fps\": %.2f, \"record_cpu_ms\": %.3f, "
        "\"host_cpu_ms\": %.3f, \"bytes_uploaded\": %.0f}\n",
        w, h, sceneName.c_str(), scene.draws.size(), move.c_str(), inFlight, frames,
        1000.0 * frames / wall, median(recordMs), median(hostMs), median(uploaded));
  }
  host.destroy();
  return 0;
}
