// Context: create a headless instance + device (owned) or wrap a host's (borrowed).
#include "gloam/context.hpp"
#include "gloam/frame_plan.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <map>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "gloam/error.hpp"
#include "scene/gpu_scene.h"
#include "vk/check.h"
#include "vk/device.h"

namespace gloam {

struct Context::State {
  // Uploaded scenes by geometry id; a view holds its scene, the context only finds it.
  std::map<uint64_t, std::weak_ptr<GpuScene>> scenes;
  bool hostHeapKept = false;  // ContextOptions::keepHostHeap took effect
};

namespace {

bool envFlag(const char* name) {
  const char* v = std::getenv(name);
  return v && *v && std::strcmp(v, "0") != 0;
}

// ContextOptions::keepHostHeap: on a CPU device, keep freed heap pages instead of returning
// them to the system each frame. Returns whether the threshold was raised.
bool keepHostHeap(const VkPhysicalDeviceProperties& p, const ContextOptions& o) {
  if (!o.keepHostHeap || p.deviceType != VK_PHYSICAL_DEVICE_TYPE_CPU) return false;
  const char* env = std::getenv("GLOAM_KEEP_HOST_HEAP");
  if (env && std::strcmp(env, "0") == 0) return false;
#if defined(__GLIBC__)
  return mallopt(M_TRIM_THRESHOLD, 256 << 20) == 1;
#else
  return false;
#endif
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

bool hasLayer(const char* name) {
  uint32_t count = 0;
  vk::check(vkEnumerateInstanceLayerProperties(&count, nullptr),
            "vkEnumerateInstanceLayerProperties");
  std::vector<VkLayerProperties> layers(count);
  vk::check(vkEnumerateInstanceLayerProperties(&count, layers.data()),
            "vkEnumerateInstanceLayerProperties");
  return std::any_of(layers.begin(), layers.end(), [&](const VkLayerProperties& l) {
    return std::strcmp(l.layerName, name) == 0;
  });
}

bool hasInstanceExtension(const char* name, const char* layer = nullptr) {
  uint32_t count = 0;
  vk::check(vkEnumerateInstanceExtensionProperties(layer, &count, nullptr),
            "vkEnumerateInstanceExtensionProperties", layer ? layer : "");
  std::vector<VkExtensionProperties> exts(count);
  vk::check(vkEnumerateInstanceExtensionProperties(layer, &count, exts.data()),
            "vkEnumerateInstanceExtensionProperties", layer ? layer : "");
  return std::any_of(exts.begin(), exts.end(), [&](const VkExtensionProperties& e) {
    return std::strcmp(e.extensionName, name) == 0;
  });
}

int typeRank(VkPhysicalDeviceType t) {
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
      return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
      return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
      return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
      return 3;
    default:
      return 4;
  }
}

// The Vulkan 1.3 features Gloam records with. Kept in one place: createHeadless enables
// them and borrow() checks the host's device supports them (docs/embedding.md).
void requireFeatures(VkPhysicalDevice pd, const std::string& deviceName) {
  VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  f12.pNext = &f13;
  VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  f2.pNext = &f12;
  vkGetPhysicalDeviceFeatures2(pd, &f2);
  std::string missing;
  if (!f12.timelineSemaphore) missing += " timelineSemaphore";
  if (!f13.dynamicRendering) missing += " dynamicRendering";
  if (!f13.synchronization2) missing += " synchronization2";
  if (!f13.maintenance4) missing += " maintenance4";
  if (!missing.empty())
    throw Error("Vulkan device '" + deviceName +
                "' lacks required Vulkan 1.2/1.3 feature(s):" + missing);
}

}  // namespace

Context::Context() : state_(std::make_unique<State>()) {}
Context::~Context() = default;

std::shared_ptr<Context> Context::createHeadless(const ContextOptions& optionsIn) {
  ContextOptions options = optionsIn;
  options.validation = options.validation || envFlag("GLOAM_VALIDATION");
  if (options.deviceName.empty()) {
    if (const char* d = std::getenv("GLOAM_DEVICE")) options.deviceName = d;
  }

  const char* kLayer = "VK_LAYER_KHRONOS_validation";
  std::vector<const char*> layers, extensions;
  if (options.validation) {
    if (!hasLayer(kLayer))
      throw Error(std::string("validation requested (GLOAM_VALIDATION=1) but ") + kLayer +
                  " is not installed (Debian: apt-get install vulkan-validationlayers)");
    layers.push_back(kLayer);
  }
  const bool debugUtils =
      hasInstanceExtension(VK_EXT_DEBUG_UTILS_EXTENSION_NAME) ||
      (options.validation && hasInstanceExtension(VK_EXT_DEBUG_UTILS_EXTENSION_NAME, kLayer));
  if (debugUtils) extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  if (options.validation && !debugUtils)
    throw Error(
        "validation requested but VK_EXT_debug_utils is unavailable, so its messages "
        "could not be received");

  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "gloam";
  app.pEngineName = "gloam";
  app.apiVersion = VK_API_VERSION_1_3;
  VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ici.pApplicationInfo = &app;
  ici.enabledLayerCount = uint32_t(layers.size());
  ici.ppEnabledLayerNames = layers.data();
  ici.enabledExtensionCount = uint32_t(extensions.size());
  ici.ppEnabledExtensionNames = extensions.data();

  // Synchronization validation is off by default in the layer; ask for it explicitly.
  VkValidationFeatureEnableEXT enables[] = {
      VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
  VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
  features.enabledValidationFeatureCount = 1;
  features.pEnabledValidationFeatures = enables;
  std::shared_ptr<Context> ctx(new Context());
  if (options.validation) ici.pNext = &features;

  VkInstance instance = VK_NULL_HANDLE;
  vk::check(vkCreateInstance(&ici, nullptr, &instance), "vkCreateInstance");
  struct InstanceGuard {
    VkInstance i;
    ~InstanceGuard() {
      if (i) vkDestroyInstance(i, nullptr);
    }
  } guard{instance};

  uint32_t count = 0;
  vk::check(vkEnumeratePhysicalDevices(instance, &count, nullptr), "vkEnumeratePhysicalDevices");
  std::vector<VkPhysicalDevice> devices(count);
  vk::check(vkEnumeratePhysicalDevices(instance, &count, devices.data()),
            "vkEnumeratePhysicalDevices");
  if (devices.empty())
    throw Error("no Vulkan device found (for CPU rendering install mesa-vulkan-drivers)");

  VkPhysicalDevice chosen = VK_NULL_HANDLE;
  std::string found;
  int bestRank = 99;
  const std::string want = lower(options.deviceName);
  for (VkPhysicalDevice pd : devices) {
    VkPhysicalDeviceProperties p;
    vkGetPhysicalDeviceProperties(pd, &p);
    found += std::string(found.empty() ? "" : ", ") + p.deviceName;
    if (p.apiVersion < VK_API_VERSION_1_3) continue;
    if (!want.empty()) {
      if (lower(p.deviceName).find(want) != std::string::npos && !chosen) chosen = pd;
      continue;
    }
    if (typeRank(p.deviceType) < bestRank) {
      bestRank = typeRank(p.deviceType);
      chosen = pd;
    }
  }
  if (!chosen) {
    if (!want.empty())
      throw Error("GLOAM_DEVICE/deviceName '" + options.deviceName +
                  "' matches no Vulkan 1.3 device (found: " + found + ")");
    throw Error("no Vulkan 1.3 device found (found: " + found + ")");
  }
  VkPhysicalDeviceProperties chosenProps;
  vkGetPhysicalDeviceProperties(chosen, &chosenProps);
  requireFeatures(chosen, chosenProps.deviceName);

  vkGetPhysicalDeviceQueueFamilyProperties(chosen, &count, nullptr);
  std::vector<VkQueueFamilyProperties> families(count);
  vkGetPhysicalDeviceQueueFamilyProperties(chosen, &count, families.data());
  uint32_t family = UINT32_MAX;
  for (uint32_t i = 0; i < count; ++i) {
    if ((families[i].queueFlags & (VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT)) ==
        (VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT)) {
      family = i;
      break;
    }
  }
  if (family == UINT32_MAX)
    throw Error(std::string("Vulkan device '") + chosenProps.deviceName +
                "' has no graphics+compute queue");

  float priority = 1.0f;
  VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  qci.queueFamilyIndex = family;
  qci.queueCount = 1;
  qci.pQueuePriorities = &priority;
  VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  f13.dynamicRendering = VK_TRUE;
  f13.synchronization2 = VK_TRUE;
  f13.maintenance4 = VK_TRUE;
  VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  f12.timelineSemaphore = VK_TRUE;  // frame completion (Renderer's frame serials)
  f12.pNext = &f13;
  VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  f2.pNext = &f12;
  VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  dci.pNext = &f2;
  dci.queueCreateInfoCount = 1;
  dci.pQueueCreateInfos = &qci;
  VkDevice device = VK_NULL_HANDLE;
  vk::check(vkCreateDevice(chosen, &dci, nullptr, &device), "vkCreateDevice",
            chosenProps.deviceName);
  VkQueue queue = VK_NULL_HANDLE;
  vkGetDeviceQueue(device, family, 0, &queue);

  guard.i = VK_NULL_HANDLE;  // vk::Device owns it from here
  try {
    ctx->device_ = std::make_unique<vk::Device>(instance, chosen, device, queue, family,
                                                vk::Device::Owned{true, true}, debugUtils, options);
  } catch (...) {
    vkDestroyDevice(device, nullptr);
    vkDestroyInstance(instance, nullptr);
    throw;
  }
  ctx->device_->name(device, VK_OBJECT_TYPE_DEVICE, "gloam.device");
  ctx->device_->name(queue, VK_OBJECT_TYPE_QUEUE, "gloam.queue");
  ctx->state_->hostHeapKept = keepHostHeap(chosenProps, options);
  return ctx;
}

std::shared_ptr<Context> Context::borrow(const BorrowedDevice& host, const ContextOptions& opts) {
  if (!host.instance || !host.physicalDevice || !host.device || !host.queue)
    throw Error("Context::borrow: instance, physicalDevice, device and queue must all be set");
  VkPhysicalDeviceProperties p;
  vkGetPhysicalDeviceProperties(host.physicalDevice, &p);
  if (p.apiVersion < VK_API_VERSION_1_3)
    throw Error(std::string("Context::borrow: device '") + p.deviceName + "' is not Vulkan 1.3");
  requireFeatures(host.physicalDevice, p.deviceName);
  std::shared_ptr<Context> ctx(new Context());
  ctx->device_ = std::make_unique<vk::Device>(
      host.instance, host.physicalDevice, host.device, host.queue, host.queueFamilyIndex,
      vk::Device::Owned{false, false}, host.debugUtilsEnabled, opts);
  ctx->state_->hostHeapKept = keepHostHeap(p, opts);
  return ctx;
}

bool Context::hostHeapKept() const {
  return state_->hostHeapKept;
}

const std::string& Context::deviceName() const {
  return device_->name();
}
const std::string& Context::driverInfo() const {
  return device_->driverInfo();
}
bool Context::validationEnabled() const {
  return device_->validation();
}
bool Context::ownsDevice() const {
  return device_->ownsDevice();
}
uint32_t Context::validationMessageCount() const {
  return device_->messageCount();
}
std::vector<ValidationMessage> Context::validationMessages() const {
  return device_->messages();
}
vk::Device& Context::device() {
  return *device_;
}

std::shared_ptr<GpuScene> Context::gpuScene(const Scene& scene, bool* uploaded,
                                            const TextureSettings& textures) {
  auto& scenes = state_->scenes;
  for (auto it = scenes.begin(); it != scenes.end();)
    it = it->second.expired() ? scenes.erase(it) : std::next(it);
  if (uploaded) *uploaded = false;
  if (auto it = scenes.find(scene.geometryId()); it != scenes.end()) {
    std::shared_ptr<GpuScene> held = it->second.lock();
    if (held && held->matches(scene) && held->textureSettings() == textures) return held;
  }
  std::shared_ptr<GpuScene> fresh = GpuScene::upload(*device_, scene, textures);
  scenes[scene.geometryId()] = fresh;
  if (uploaded) *uploaded = true;
  return fresh;
}

DeviceLimits Context::limits() const {
  const VkPhysicalDeviceLimits& l = device_->properties().limits;
  DeviceLimits d;
  d.maxImageDimension2D = l.maxImageDimension2D;
  d.maxStorageBufferRange = l.maxStorageBufferRange;
  d.maxComputeWorkGroupCount[0] = l.maxComputeWorkGroupCount[0];
  d.maxComputeWorkGroupCount[1] = l.maxComputeWorkGroupCount[1];
  d.maxColorAttachments = l.maxColorAttachments;
  d.maxTexelBufferElements = l.maxTexelBufferElements;
  // llvmpipe ends every loop of a shader invocation once they have run 65535 iterations in
  // all (Mesa's LP_MAX_TGSI_LOOP_ITERATIONS, one counter for all loops): a longer light loop
  // would silently skip the lights after it.
  if (device_->driverId() == VK_DRIVER_ID_MESA_LLVMPIPE) d.maxShaderLoopIterations = 65535;
  return d;
}

std::string Context::loadPipelineCache(const std::vector<uint8_t>& data) {
  return device_->loadPipelineCache(data);
}

std::vector<uint8_t> Context::pipelineCacheData() const {
  return device_->pipelineCacheData();
}

}  // namespace gloam
