// embed: a host application that owns its Vulkan instance, device, queue and three target
// images (a swapchain's worth, B8G8R8A8_SRGB), lends them to Gloam, and runs a frame loop
// with three frames in flight: each frame moves an object, records Gloam's frame into its
// own command buffer, adds a pass of its own (a small checker badge copied into the corner:
// a text-free overlay) and submits without waiting; the host waits only before reusing a
// frame's command buffer and image. The last frame (the object back at its start) is read
// back and written as a PNG.
//
// Ownership: everything created here is destroyed here. Context::borrow() never destroys the
// borrowed handles; the Renderer and Context must be destroyed before the device.
// Image layouts: the target starts UNDEFINED; Renderer::record() leaves it in the layout we
// ask for (TRANSFER_DST, since our own pass copies into it next), with a barrier that waits
// for Gloam's write before our copy stage runs.
#include <vulkan/vulkan.h>
#include <gloam/gloam.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <utility>
#include <vector>

#define CHECK(call)                                                           \
  do {                                                                        \
    if ((call) != VK_SUCCESS) {                                               \
      std::fprintf(stderr, "embed: %s failed at line %d\n", #call, __LINE__); \
      std::exit(1);                                                           \
    }                                                                         \
  } while (0)

static uint32_t memoryType(VkPhysicalDevice pd, uint32_t bits, VkMemoryPropertyFlags want) {
  VkPhysicalDeviceMemoryProperties props;
  vkGetPhysicalDeviceMemoryProperties(pd, &props);
  for (uint32_t i = 0; i < props.memoryTypeCount; ++i)
    if ((bits & (1u << i)) && (props.memoryTypes[i].propertyFlags & want) == want) return i;
  std::fprintf(stderr, "embed: no memory type\n");
  std::exit(1);
}

int main(int argc, char** argv) {
  const char* out = argc > 1 ? argv[1] : "embed.png";
  const uint32_t W = 320, H = 180;
  const bool validation = std::getenv("GLOAM_VALIDATION") != nullptr;

  // 1. The host's own Vulkan 1.3 instance and device, with the features Gloam needs.
  const char* layer = "VK_LAYER_KHRONOS_validation";
  const char* ext = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.apiVersion = VK_API_VERSION_1_3;
  VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ici.pApplicationInfo = &app;
  ici.enabledLayerCount = validation ? 1 : 0;
  ici.ppEnabledLayerNames = &layer;
  ici.enabledExtensionCount = 1;
  ici.ppEnabledExtensionNames = &ext;
  VkInstance instance;
  CHECK(vkCreateInstance(&ici, nullptr, &instance));
  uint32_t n = 1;
  VkPhysicalDevice pd;
  if (vkEnumeratePhysicalDevices(instance, &n, &pd) < 0 || n == 0) return 1;
  uint32_t family = 0;  // lavapipe and most GPUs: family 0 does graphics + compute
  VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  f13.dynamicRendering = f13.synchronization2 = f13.maintenance4 = VK_TRUE;
  float prio = 1.0f;
  VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  qci.queueFamilyIndex = family;
  qci.queueCount = 1;
  qci.pQueuePriorities = &prio;
  VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  f12.timelineSemaphore = VK_TRUE;  // Gloam's frame completion (FrameSignal)
  f12.pNext = &f13;
  dci.pNext = &f12;
  dci.queueCreateInfoCount = 1;
  dci.pQueueCreateInfos = &qci;
  VkDevice device;
  CHECK(vkCreateDevice(pd, &dci, nullptr, &device));
  VkQueue queue;
  vkGetDeviceQueue(device, family, 0, &queue);

  // 2. The host's target images (like swapchain images: BGRA, sRGB, colour attachments) and a
  // host-visible buffer to read the last one back (and hold the badge).
  constexpr uint32_t kInFlight = 3, kFrames = 12;
  VkImageCreateInfo ii{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  ii.imageType = VK_IMAGE_TYPE_2D;
  ii.format = VK_FORMAT_B8G8R8A8_SRGB;
  ii.extent = {W, H, 1};
  ii.mipLevels = ii.arrayLayers = 1;
  ii.samples = VK_SAMPLE_COUNT_1_BIT;
  ii.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
             VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  VkImage targets[kInFlight];
  VkDeviceMemory targetMemory[kInFlight];
  VkMemoryRequirements req;
  VkMemoryAllocateInfo mai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  for (uint32_t i = 0; i < kInFlight; ++i) {
    CHECK(vkCreateImage(device, &ii, nullptr, &targets[i]));
    vkGetImageMemoryRequirements(device, targets[i], &req);
    mai.allocationSize = req.size;
    mai.memoryTypeIndex = memoryType(pd, req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    CHECK(vkAllocateMemory(device, &mai, nullptr, &targetMemory[i]));
    CHECK(vkBindImageMemory(device, targets[i], targetMemory[i], 0));
  }
  const VkDeviceSize badgeOffset = VkDeviceSize(W) * H * 4, badge = 16;
  VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  bi.size = badgeOffset + badge * badge * 4;
  bi.usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT;
  VkBuffer host;
  CHECK(vkCreateBuffer(device, &bi, nullptr, &host));
  vkGetBufferMemoryRequirements(device, host, &req);
  mai.allocationSize = req.size;
  mai.memoryTypeIndex =
      memoryType(pd, req.memoryTypeBits,
                 VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
  VkDeviceMemory hostMemory;
  CHECK(vkAllocateMemory(device, &mai, nullptr, &hostMemory));
  CHECK(vkBindBufferMemory(device, host, hostMemory, 0));
  uint8_t* mapped = nullptr;
  CHECK(vkMapMemory(device, hostMemory, 0, VK_WHOLE_SIZE, 0, reinterpret_cast<void**>(&mapped)));
  for (uint32_t y = 0; y < badge; ++y)  // the overlay: a black-and-yellow checker badge
    for (uint32_t x = 0; x < badge; ++x) {
      uint8_t* px = mapped + badgeOffset + (y * badge + x) * 4;  // B, G, R, A
      const bool on = ((x / 4) + (y / 4)) % 2 == 0;
      px[0] = 0, px[1] = on ? 220 : 0, px[2] = on ? 255 : 0, px[3] = 255;
    }

  VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;  // each frame's buffer is reused
  pci.queueFamilyIndex = family;
  VkCommandPool pool;
  CHECK(vkCreateCommandPool(device, &pci, nullptr, &pool));
  VkCommandBufferAllocateInfo cai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  cai.commandPool = pool;
  cai.commandBufferCount = kInFlight;
  VkCommandBuffer cmds[kInFlight];
  CHECK(vkAllocateCommandBuffers(device, &cai, cmds));
  VkFence fences[kInFlight];
  for (VkFence& f : fences) {
    VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    fci.flags = VK_FENCE_CREATE_SIGNALED_BIT;
    CHECK(vkCreateFence(device, &fci, nullptr, &f));
  }

  int rc = 0;
  {
    // 3. Lend the device to Gloam. Its Renderer gets as many frame slots as we keep frames in
    // flight, so recording frame k never finds frame k-3's slot busy once we waited for it.
    auto ctx = gloam::Context::borrow({instance, pd, device, queue, family, true});
    gloam::Scene scene = gloam::Scene::demo("courtyard");
    gloam::Settings settings;
    settings.width = W;
    settings.height = H;
    // The world-unit defaults (AO radius, SSR thickness) sized to this scene, as gloam does.
    gloam::scaleToScene(settings, scene.features().size);
    gloam::RendererOptions options;
    options.framesInFlight = kInFlight;
    gloam::Renderer renderer(ctx, settings, options);
    // The moving object: the draw of the scene's largest mesh bobs up and down, and is back
    // at its start in the last frame (so the PNG can be compared with `gloam render`).
    size_t moving = 0;
    for (size_t d = 0; d < scene.draws.size(); ++d)
      if (scene.meshes[scene.draws[d].mesh].vertices.size() >
          scene.meshes[scene.draws[moving].mesh].vertices.size())
        moving = d;
    const glm::mat4 start = scene.draws[moving].transform;

    for (uint32_t k = 0; k < kFrames; ++k) {
      const uint32_t f = k % kInFlight;
      const bool last = k + 1 == kFrames;
      // Wait for the frame that last used this command buffer and image (frame k-3).
      CHECK(vkWaitForFences(device, 1, &fences[f], VK_TRUE, UINT64_MAX));
      CHECK(vkResetFences(device, 1, &fences[f]));
      const float lift = last ? 0.0f : 0.8f * std::sin(0.7f * float(k + 1));
      glm::mat4 moved = start;
      moved[3] += glm::vec4(0.0f, lift, 0.0f, 0.0f);
      scene.draws[moving].transform = moved;  // Gloam uploads only this draw's placement

      VkCommandBuffer cmd = cmds[f];
      const VkImage target = targets[f];
      CHECK(vkResetCommandBuffer(cmd, 0));
      VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
      CHECK(vkBeginCommandBuffer(cmd, &begin));
      gloam::HostTarget t;
      t.image = target;
      t.format = ii.format;
      t.width = W;
      t.height = H;
      t.usage = ii.usage;  // BGRA: Gloam draws it (COLOR_ATTACHMENT), encoding sRGB once
      t.layoutBefore = VK_IMAGE_LAYOUT_UNDEFINED;
      t.stageBefore = VK_PIPELINE_STAGE_2_NONE;
      t.accessBefore = VK_ACCESS_2_NONE;
      t.layoutAfter = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;  // our copy comes next
      t.stageAfter = VK_PIPELINE_STAGE_2_COPY_BIT;
      t.accessAfter = VK_ACCESS_2_TRANSFER_WRITE_BIT;
      const gloam::FrameSignal done = renderer.record(cmd, scene, scene.cameras.at(0), t);

      // 4. Our own pass: the badge into the top-left corner; the last frame is read back.
      VkBufferImageCopy region{};
      region.bufferOffset = badgeOffset;
      region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
      region.imageOffset = {8, 8, 0};
      region.imageExtent = {uint32_t(badge), uint32_t(badge), 1};
      vkCmdCopyBufferToImage(cmd, host, target, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
      if (last) {
        VkImageMemoryBarrier2 toSrc{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
        toSrc.srcStageMask = toSrc.dstStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
        toSrc.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
        toSrc.dstAccessMask = VK_ACCESS_2_TRANSFER_READ_BIT;
        toSrc.oldLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
        toSrc.newLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
        toSrc.srcQueueFamilyIndex = toSrc.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        toSrc.image = target;
        toSrc.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
        dep.imageMemoryBarrierCount = 1;
        dep.pImageMemoryBarriers = &toSrc;
        vkCmdPipelineBarrier2(cmd, &dep);
        VkBufferImageCopy all{};
        all.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        all.imageExtent = {W, H, 1};
        vkCmdCopyImageToBuffer(cmd, target, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, host, 1, &all);
        VkBufferMemoryBarrier2 toHost{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2};
        toHost.srcStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
        toHost.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
        toHost.dstStageMask = VK_PIPELINE_STAGE_2_HOST_BIT;
        toHost.dstAccessMask = VK_ACCESS_2_HOST_READ_BIT;
        toHost.srcQueueFamilyIndex = toHost.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        toHost.buffer = host;
        toHost.size = VK_WHOLE_SIZE;
        VkDependencyInfo dep2{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
        dep2.bufferMemoryBarrierCount = 1;
        dep2.pBufferMemoryBarriers = &toHost;
        vkCmdPipelineBarrier2(cmd, &dep2);
      }
      CHECK(vkEndCommandBuffer(cmd));

      // 5. Submit without waiting, signalling Gloam's timeline (so it knows when the frame
      // completed) and our fence (so we know when the command buffer and image are free).
      VkCommandBufferSubmitInfo cbi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
      cbi.commandBuffer = cmd;
      VkSemaphoreSubmitInfo signal{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
      signal.semaphore = done.semaphore;
      signal.value = done.value;
      signal.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
      VkSubmitInfo2 si{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
      si.commandBufferInfoCount = 1;
      si.pCommandBufferInfos = &cbi;
      si.signalSemaphoreInfoCount = 1;
      si.pSignalSemaphoreInfos = &signal;
      CHECK(vkQueueSubmit2(queue, 1, &si, fences[f]));
    }
    CHECK(vkWaitForFences(device, kInFlight, fences, VK_TRUE, UINT64_MAX));
    for (uint32_t i = 0; i < badgeOffset; i += 4) std::swap(mapped[i], mapped[i + 2]);  // to RGBA
    std::vector<uint8_t> pixels(mapped, mapped + badgeOffset);
    gloam::writePng(out, W, H, pixels);
    std::printf("embed: wrote %s (%ux%u) on %s\n", out, W, H, ctx->deviceName().c_str());
    if (ctx->validationMessageCount() > 0) {
      std::fprintf(stderr, "embed: %u validation message(s)\n", ctx->validationMessageCount());
      for (const gloam::ValidationMessage& m : ctx->validationMessages())
        std::fprintf(stderr, "  %s\n", m.text.c_str());
      rc = 3;
    }
  }  // Gloam's renderer and context go first; the handles are still ours.

  for (VkFence f : fences) vkDestroyFence(device, f, nullptr);
  vkDestroyCommandPool(device, pool, nullptr);
  vkUnmapMemory(device, hostMemory);
  vkDestroyBuffer(device, host, nullptr);
  vkFreeMemory(device, hostMemory, nullptr);
  for (uint32_t i = 0; i < kInFlight; ++i) {
    vkDestroyImage(device, targets[i], nullptr);
    vkFreeMemory(device, targetMemory[i], nullptr);
  }
  vkDestroyDevice(device, nullptr);
  vkDestroyInstance(instance, nullptr);
  return rc;
}
