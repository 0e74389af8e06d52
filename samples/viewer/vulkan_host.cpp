#include "vulkan_host.h"

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "gloam/error.hpp"

namespace viewer {

namespace {

std::atomic<uint32_t> gMessages{0};

void check(VkResult r, const char* call, const std::string& object = "") {
  if (r >= 0) return;
  throw gloam::Error(std::string(call) + " failed (VkResult " + std::to_string(int(r)) + ")" +
                     (object.empty() ? "" : " for " + object));
}

VKAPI_ATTR VkBool32 VKAPI_CALL onMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                         VkDebugUtilsMessageTypeFlagsEXT,
                                         const VkDebugUtilsMessengerCallbackDataEXT* data, void*) {
  gMessages++;
  std::fprintf(stderr, "gloam-viewer: validation %s [%s]: %s\n",
               (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) ? "error" : "warning",
               data->pMessageIdName ? data->pMessageIdName : "",
               data->pMessage ? data->pMessage : "");
  return VK_FALSE;
}

VkDebugUtilsMessengerCreateInfoEXT messengerInfo() {
  VkDebugUtilsMessengerCreateInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                         VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                     VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                     VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  info.pfnUserCallback = onMessage;
  return info;
}

}  // namespace

VulkanHost::VulkanHost(GLFWwindow* window, bool validation)
    : window_(window), validation_(validation) {
  // Instance: what GLFW needs for the surface, debug utils for names, labels and messages,
  // and, when asked, the validation layer with synchronization validation (as the CLI does).
  uint32_t glfwCount = 0;
  const char** glfwExts = glfwGetRequiredInstanceExtensions(&glfwCount);
  if (!glfwExts) throw gloam::Error("GLFW found no Vulkan window-system support");
  std::vector<const char*> exts(glfwExts, glfwExts + glfwCount);
  exts.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  const char* layer = "VK_LAYER_KHRONOS_validation";
  if (validation) {
    uint32_t n = 0;
    vkEnumerateInstanceLayerProperties(&n, nullptr);
    std::vector<VkLayerProperties> layers(n);
    vkEnumerateInstanceLayerProperties(&n, layers.data());
    if (std::none_of(layers.begin(), layers.end(), [&](const VkLayerProperties& l) {
          return std::strcmp(l.layerName, layer) == 0;
        }))
      throw gloam::Error(std::string("validation requested (GLOAM_VALIDATION=1) but ") + layer +
                         " is not installed (Debian: apt-get install vulkan-validationlayers)");
  }
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "gloam-viewer";
  app.pEngineName = "gloam";
  app.apiVersion = VK_API_VERSION_1_3;
  VkValidationFeatureEnableEXT sync = VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT;
  VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
  features.enabledValidationFeatureCount = 1;
  features.pEnabledValidationFeatures = &sync;
  // Chained into instance creation too, so messages from vkCreate/DestroyInstance count.
  VkDebugUtilsMessengerCreateInfoEXT messenger = messengerInfo();
  messenger.pNext = validation ? &features : nullptr;
  VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ici.pNext = &messenger;
  ici.pApplicationInfo = &app;
  ici.enabledLayerCount = validation ? 1 : 0;
  ici.ppEnabledLayerNames = &layer;
  ici.enabledExtensionCount = uint32_t(exts.size());
  ici.ppEnabledExtensionNames = exts.data();
  check(vkCreateInstance(&ici, nullptr, &instance), "vkCreateInstance");
  auto createMessenger = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
      vkGetInstanceProcAddr(instance, "vkCreateDebugUtilsMessengerEXT"));
  messenger.pNext = nullptr;
  check(createMessenger(instance, &messenger, nullptr, &messenger_),
        "vkCreateDebugUtilsMessengerEXT");
  setObjectName_ = reinterpret_cast<PFN_vkSetDebugUtilsObjectNameEXT>(
      vkGetInstanceProcAddr(instance, "vkSetDebugUtilsObjectNameEXT"));
  beginLabel_ = reinterpret_cast<PFN_vkCmdBeginDebugUtilsLabelEXT>(
      vkGetInstanceProcAddr(instance, "vkCmdBeginDebugUtilsLabelEXT"));
  endLabel_ = reinterpret_cast<PFN_vkCmdEndDebugUtilsLabelEXT>(
      vkGetInstanceProcAddr(instance, "vkCmdEndDebugUtilsLabelEXT"));

  check(glfwCreateWindowSurface(instance, window_, nullptr, &surface), "glfwCreateWindowSurface");

  // Device: the first Vulkan 1.3 device (GLOAM_DEVICE picks by name, as for the CLI) with
  // a graphics + compute queue family that can present to the window.
  uint32_t count = 0;
  check(vkEnumeratePhysicalDevices(instance, &count, nullptr), "vkEnumeratePhysicalDevices");
  std::vector<VkPhysicalDevice> devices(count);
  check(vkEnumeratePhysicalDevices(instance, &count, devices.data()), "vkEnumeratePhysicalDevices");
  const char* want = std::getenv("GLOAM_DEVICE");
  std::string found;
  for (VkPhysicalDevice pd : devices) {
    VkPhysicalDeviceProperties p;
    vkGetPhysicalDeviceProperties(pd, &p);
    found += std::string(found.empty() ? "" : ", ") + p.deviceName;
    if (p.apiVersion < VK_API_VERSION_1_3) continue;
    if (want && *want && !std::strstr(p.deviceName, want)) continue;
    uint32_t nf = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &nf, nullptr);
    std::vector<VkQueueFamilyProperties> fams(nf);
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &nf, fams.data());
    for (uint32_t i = 0; i < nf && !physical; ++i) {
      VkBool32 present = VK_FALSE;
      vkGetPhysicalDeviceSurfaceSupportKHR(pd, i, surface, &present);
      const VkQueueFlags gc = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
      if (present && (fams[i].queueFlags & gc) == gc) {
        physical = pd;
        family = i;
      }
    }
    if (physical) break;
  }
  if (!physical)
    throw gloam::Error(
        "no Vulkan 1.3 device with a graphics+compute queue that can present to "
        "the window (found: " +
        found + ")");

  // The features Gloam needs (docs/embedding.md) plus the swapchain.
  float priority = 1.0f;
  VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  qci.queueFamilyIndex = family;
  qci.queueCount = 1;
  qci.pQueuePriorities = &priority;
  VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  f13.dynamicRendering = f13.synchronization2 = f13.maintenance4 = VK_TRUE;
  VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  f12.timelineSemaphore = VK_TRUE;
  f12.pNext = &f13;
  const char* swapchainExt = VK_KHR_SWAPCHAIN_EXTENSION_NAME;
  VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  dci.pNext = &f12;
  dci.queueCreateInfoCount = 1;
  dci.pQueueCreateInfos = &qci;
  dci.enabledExtensionCount = 1;
  dci.ppEnabledExtensionNames = &swapchainExt;
  check(vkCreateDevice(physical, &dci, nullptr, &device), "vkCreateDevice");
  vkGetDeviceQueue(device, family, 0, &queue);
  name(device, VK_OBJECT_TYPE_DEVICE, "viewer.device");
  name(queue, VK_OBJECT_TYPE_QUEUE, "viewer.queue");
  // The surface stays unnamed: it is an instance-level object, and naming it through the
  // device crashes lavapipe 22.3 (a free() of a bad pointer inside vkSetDebugUtilsObjectNameEXT).

  VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pci.queueFamilyIndex = family;
  check(vkCreateCommandPool(device, &pci, nullptr, &pool), "vkCreateCommandPool",
        "viewer.commands");
  name(pool, VK_OBJECT_TYPE_COMMAND_POOL, "viewer.commands");
  for (uint32_t f = 0; f < kFramesInFlight; ++f) {
    const std::string n = "viewer.frame" + std::to_string(f);
    VkCommandBufferAllocateInfo cai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    cai.commandPool = pool;
    cai.commandBufferCount = 1;
    check(vkAllocateCommandBuffers(device, &cai, &frames[f].cmd), "vkAllocateCommandBuffers",
          n.c_str());
    name(frames[f].cmd, VK_OBJECT_TYPE_COMMAND_BUFFER, n);
    VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    fci.flags = VK_FENCE_CREATE_SIGNALED_BIT;  // the first frames have nothing to wait for
    check(vkCreateFence(device, &fci, nullptr, &frames[f].fence), "vkCreateFence", n.c_str());
    name(frames[f].fence, VK_OBJECT_TYPE_FENCE, n);
    VkSemaphoreCreateInfo sci{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    check(vkCreateSemaphore(device, &sci, nullptr, &frames[f].acquired), "vkCreateSemaphore",
          (n + ".acquired").c_str());
    name(frames[f].acquired, VK_OBJECT_TYPE_SEMAPHORE, n + ".acquired");
  }

  VkDescriptorPoolSize sizes{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 4};
  VkDescriptorPoolCreateInfo dpi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  dpi.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
  dpi.maxSets = 4;
  dpi.poolSizeCount = 1;
  dpi.pPoolSizes = &sizes;
  check(vkCreateDescriptorPool(device, &dpi, nullptr, &uiDescriptors), "vkCreateDescriptorPool",
        "viewer.ui.descriptors");
  name(uiDescriptors, VK_OBJECT_TYPE_DESCRIPTOR_POOL, "viewer.ui.descriptors");
}

VulkanHost::~VulkanHost() {
  if (device) (void)vkDeviceWaitIdle(device);
  destroySwapchainViews();
  if (swapchain_) vkDestroySwapchainKHR(device, swapchain_, nullptr);
  if (uiPass) vkDestroyRenderPass(device, uiPass, nullptr);
  if (uiDescriptors) vkDestroyDescriptorPool(device, uiDescriptors, nullptr);
  for (const FrameSync& f : frames) {
    if (f.acquired) vkDestroySemaphore(device, f.acquired, nullptr);
    if (f.fence) vkDestroyFence(device, f.fence, nullptr);
  }
  if (pool) vkDestroyCommandPool(device, pool, nullptr);
  if (device) vkDestroyDevice(device, nullptr);
  if (surface) vkDestroySurfaceKHR(instance, surface, nullptr);
  if (messenger_) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
    destroy(instance, messenger_, nullptr);
  }
  if (instance) vkDestroyInstance(instance, nullptr);
}

uint32_t VulkanHost::validationMessages() {
  return gMessages.load();
}

gloam::BorrowedDevice VulkanHost::borrowed() const {
  return {instance, physical, device, queue, family, true};
}

void VulkanHost::setName(VkObjectType type, uint64_t handle, const std::string& n) const {
  if (!setObjectName_ || handle == 0) return;
  VkDebugUtilsObjectNameInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_OBJECT_NAME_INFO_EXT};
  info.objectType = type;
  info.objectHandle = handle;
  info.pObjectName = n.c_str();
  setObjectName_(device, &info);
}

void VulkanHost::beginLabel(VkCommandBuffer c, const char* label) const {
  if (!beginLabel_) return;
  VkDebugUtilsLabelEXT l{VK_STRUCTURE_TYPE_DEBUG_UTILS_LABEL_EXT};
  l.pLabelName = label;
  beginLabel_(c, &l);
}

void VulkanHost::endLabel(VkCommandBuffer c) const {
  if (endLabel_) endLabel_(c);
}

uint32_t VulkanHost::memoryType(uint32_t bits, VkMemoryPropertyFlags want) const {
  VkPhysicalDeviceMemoryProperties props;
  vkGetPhysicalDeviceMemoryProperties(physical, &props);
  for (uint32_t i = 0; i < props.memoryTypeCount; ++i)
    if ((bits & (1u << i)) && (props.memoryTypes[i].propertyFlags & want) == want) return i;
  throw gloam::Error("no Vulkan memory type with the properties the viewer needs");
}

void VulkanHost::waitFrames() const {
  for (const FrameSync& f : frames)
    check(vkWaitForFences(device, 1, &f.fence, VK_TRUE, UINT64_MAX), "vkWaitForFences",
          "viewer.frames");
}

void VulkanHost::submitOnce(const char* what, void (*fn)(VkCommandBuffer, void*), void* user) {
  waitFrames();
  VkCommandBuffer cmd = frames[0].cmd;
  check(vkResetCommandBuffer(cmd, 0), "vkResetCommandBuffer", what);
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check(vkBeginCommandBuffer(cmd, &begin), "vkBeginCommandBuffer", what);
  beginLabel(cmd, what);
  fn(cmd, user);
  endLabel(cmd);
  check(vkEndCommandBuffer(cmd), "vkEndCommandBuffer", what);
  VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cmd;
  check(vkQueueSubmit(queue, 1, &si, VK_NULL_HANDLE), "vkQueueSubmit", what);
  check(vkQueueWaitIdle(queue), "vkQueueWaitIdle", what);
}

void VulkanHost::destroySwapchainViews() {
  for (VkFramebuffer f : framebuffers) vkDestroyFramebuffer(device, f, nullptr);
  for (VkImageView v : views) vkDestroyImageView(device, v, nullptr);
  for (VkSemaphore s : rendered) vkDestroySemaphore(device, s, nullptr);
  framebuffers.clear();
  views.clear();
  rendered.clear();
  images.clear();
}

// The pass ImGui draws in: on top of Gloam's image (load), left as a colour attachment; the
// viewer's own barrier then moves it to PRESENT_SRC (or TRANSFER_SRC for a screenshot).
void VulkanHost::createRenderPass() {
  VkAttachmentDescription color{};
  color.format = format;
  color.samples = VK_SAMPLE_COUNT_1_BIT;
  color.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
  color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  color.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  color.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  color.initialLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  color.finalLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkSubpassDescription sub{};
  sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  sub.colorAttachmentCount = 1;
  sub.pColorAttachments = &ref;
  // Gloam's record() makes its write available to colour-attachment reads and writes; these
  // chain onto that barrier and onto the viewer's barrier after the pass.
  VkSubpassDependency deps[2]{};
  deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
  deps[0].dstSubpass = 0;
  deps[0].srcStageMask = deps[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  deps[0].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  deps[0].dstAccessMask =
      VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  deps[1].srcSubpass = 0;
  deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
  deps[1].srcStageMask = deps[1].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  deps[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  deps[1].dstAccessMask = 0;
  VkRenderPassCreateInfo rpi{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
  rpi.attachmentCount = 1;
  rpi.pAttachments = &color;
  rpi.subpassCount = 1;
  rpi.pSubpasses = &sub;
  rpi.dependencyCount = 2;
  rpi.pDependencies = deps;
  check(vkCreateRenderPass(device, &rpi, nullptr, &uiPass), "vkCreateRenderPass", "viewer.ui");
  name(uiPass, VK_OBJECT_TYPE_RENDER_PASS, "viewer.ui");
}

bool VulkanHost::recreateSwapchain() {
  VkSurfaceCapabilitiesKHR caps;
  check(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(physical, surface, &caps),
        "vkGetPhysicalDeviceSurfaceCapabilitiesKHR", "viewer.surface");
  VkExtent2D want = caps.currentExtent;
  if (want.width == UINT32_MAX) {  // the surface takes the swapchain's size
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    want = {std::clamp(uint32_t(w), caps.minImageExtent.width, caps.maxImageExtent.width),
            std::clamp(uint32_t(h), caps.minImageExtent.height, caps.maxImageExtent.height)};
  }
  if (want.width == 0 || want.height == 0) return false;  // minimised: wait

  if (format == VK_FORMAT_UNDEFINED) {
    // UNORM: Gloam's LDR bytes are already sRGB-encoded (and so are ImGui's colours).
    uint32_t n = 0;
    vkGetPhysicalDeviceSurfaceFormatsKHR(physical, surface, &n, nullptr);
    std::vector<VkSurfaceFormatKHR> formats(n);
    vkGetPhysicalDeviceSurfaceFormatsKHR(physical, surface, &n, formats.data());
    for (VkFormat f : {VK_FORMAT_B8G8R8A8_UNORM, VK_FORMAT_R8G8B8A8_UNORM})
      for (const VkSurfaceFormatKHR& sf : formats)
        if (format == VK_FORMAT_UNDEFINED && sf.format == f &&
            sf.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR)
          format = f;
    if (format == VK_FORMAT_UNDEFINED)
      throw gloam::Error("the window surface offers no B8G8R8A8_UNORM or R8G8B8A8_UNORM format");
    createRenderPass();
  }
  if (!(caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_DST_BIT))
    throw gloam::Error("the window surface's images cannot be transfer destinations");
  transferSrc = (caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT) != 0;

  check(vkDeviceWaitIdle(device), "vkDeviceWaitIdle", "swapchain");
  VkSwapchainCreateInfoKHR sci{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
  sci.surface = surface;
  sci.minImageCount = caps.minImageCount + 1;
  if (caps.maxImageCount > 0) sci.minImageCount = std::min(sci.minImageCount, caps.maxImageCount);
  minImageCount = std::max(2u, sci.minImageCount);
  sci.imageFormat = format;
  sci.imageColorSpace = VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
  sci.imageExtent = want;
  sci.imageArrayLayers = 1;
  sci.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
                   (transferSrc ? VK_IMAGE_USAGE_TRANSFER_SRC_BIT : 0);
  sci.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  sci.preTransform = caps.currentTransform;
  sci.compositeAlpha = (caps.supportedCompositeAlpha & VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR)
                           ? VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR
                           : VkCompositeAlphaFlagBitsKHR(caps.supportedCompositeAlpha &
                                                         -caps.supportedCompositeAlpha);
  sci.presentMode = VK_PRESENT_MODE_FIFO_KHR;  // always available; no tearing, no busy loop
  sci.clipped = VK_TRUE;
  sci.oldSwapchain = swapchain_;
  VkSwapchainKHR fresh = VK_NULL_HANDLE;
  check(vkCreateSwapchainKHR(device, &sci, nullptr, &fresh), "vkCreateSwapchainKHR");
  destroySwapchainViews();
  if (swapchain_) vkDestroySwapchainKHR(device, swapchain_, nullptr);
  swapchain_ = fresh;
  extent = want;
  const std::string gen = std::to_string(++swapchainGeneration_);
  name(swapchain_, VK_OBJECT_TYPE_SWAPCHAIN_KHR, "viewer.swapchain#" + gen);

  uint32_t n = 0;
  check(vkGetSwapchainImagesKHR(device, swapchain_, &n, nullptr), "vkGetSwapchainImagesKHR");
  images.resize(n);
  check(vkGetSwapchainImagesKHR(device, swapchain_, &n, images.data()), "vkGetSwapchainImagesKHR");
  for (uint32_t i = 0; i < n; ++i) {
    const std::string tag = "#" + gen + "." + std::to_string(i);
    name(images[i], VK_OBJECT_TYPE_IMAGE, "viewer.swapchain.image" + tag);
    VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vci.image = images[i];
    vci.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vci.format = format;
    vci.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VkImageView view = VK_NULL_HANDLE;
    check(vkCreateImageView(device, &vci, nullptr, &view), "vkCreateImageView");
    views.push_back(view);
    name(view, VK_OBJECT_TYPE_IMAGE_VIEW, "viewer.swapchain.view" + tag);
    VkFramebufferCreateInfo fci{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
    fci.renderPass = uiPass;
    fci.attachmentCount = 1;
    fci.pAttachments = &view;
    fci.width = extent.width;
    fci.height = extent.height;
    fci.layers = 1;
    VkFramebuffer fb = VK_NULL_HANDLE;
    check(vkCreateFramebuffer(device, &fci, nullptr, &fb), "vkCreateFramebuffer");
    framebuffers.push_back(fb);
    name(fb, VK_OBJECT_TYPE_FRAMEBUFFER, "viewer.ui.framebuffer" + tag);
    VkSemaphoreCreateInfo semi{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    VkSemaphore s = VK_NULL_HANDLE;
    check(vkCreateSemaphore(device, &semi, nullptr, &s), "vkCreateSemaphore");
    rendered.push_back(s);
    name(s, VK_OBJECT_TYPE_SEMAPHORE, "viewer.rendered" + tag);
  }
  return true;
}

}  // namespace viewer
