// A host application that owns its Vulkan instance, device and queue, lends them to Gloam
// with Context::borrow, renders one frame of the demo scene, and checks the result.
// Gloam must not destroy the borrowed handles: this program destroys them itself at the end
// (with validation on, a double destroy would be reported).
#include <vulkan/vulkan.h>
#include <gloam/gloam.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

static int fail(const char* what) {
  std::fprintf(stderr, "consumer: %s\n", what);
  return 1;
}

int main(int argc, char** argv) {
  const bool validation = std::getenv("GLOAM_VALIDATION") != nullptr;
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
  if (vkCreateInstance(&ici, nullptr, &instance) != VK_SUCCESS) return fail("vkCreateInstance");

  uint32_t n = 0;
  vkEnumeratePhysicalDevices(instance, &n, nullptr);
  std::vector<VkPhysicalDevice> pds(n);
  vkEnumeratePhysicalDevices(instance, &n, pds.data());
  if (pds.empty()) return fail("no Vulkan device");
  VkPhysicalDevice pd = pds[0];
  vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, nullptr);
  std::vector<VkQueueFamilyProperties> fam(n);
  vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, fam.data());
  uint32_t family = 0;
  while (family < n && !(fam[family].queueFlags & VK_QUEUE_GRAPHICS_BIT)) ++family;

  // The features Gloam needs from a host device (docs/embedding.md).
  VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  f13.dynamicRendering = VK_TRUE;
  f13.synchronization2 = VK_TRUE;
  f13.maintenance4 = VK_TRUE;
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
  if (vkCreateDevice(pd, &dci, nullptr, &device) != VK_SUCCESS) return fail("vkCreateDevice");
  VkQueue queue;
  vkGetDeviceQueue(device, family, 0, &queue);

  int rc = 0;
  try {
    gloam::BorrowedDevice host{instance, pd, device, queue, family, true};
    auto ctx = gloam::Context::borrow(host);
    if (ctx->ownsDevice()) return fail("a borrowed context must not own the device");
    gloam::Scene scene = gloam::Scene::demo("courtyard");
    gloam::Settings settings;
    settings.width = 160;
    settings.height = 90;
    settings.aovs = gloam::AovSet::all();
    {
      gloam::Renderer renderer(ctx, settings);
      gloam::Frame frame = renderer.render(scene, scene.cameras.at(0));
      double sum = 0;
      for (float v : frame.beauty.pixels) {
        if (!std::isfinite(v)) return fail("non-finite beauty");
        sum += v;
      }
      if (!(sum > 0)) return fail("black frame");
      if (argc > 1) gloam::writeExr(argv[1], frame);
      std::printf("consumer: rendered %ux%u on %s, %.2f ms GPU\n", frame.width, frame.height,
                  ctx->deviceName().c_str(), frame.stats.frameMs);
    }
    if (ctx->validationMessageCount() != 0) rc = fail("validation messages");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    rc = 1;
  }
  // Gloam is gone; the handles are still ours to destroy.
  vkDestroyDevice(device, nullptr);
  vkDestroyInstance(instance, nullptr);
  return rc;
}
