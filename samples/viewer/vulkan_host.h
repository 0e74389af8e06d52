#pragma once
// The viewer's own Vulkan objects: instance (with the validation layer when asked), device,
// queue, window surface, FIFO swapchain, the render pass ImGui draws in, and one frame's
// command buffer and synchronisation. Gloam borrows the instance, device and queue
// (Context::borrow) and never destroys them; everything here is destroyed here.
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "gloam/context.hpp"

namespace viewer {

class VulkanHost {
 public:
  VulkanHost(GLFWwindow* window, bool validation);
  ~VulkanHost();
  VulkanHost(const VulkanHost&) = delete;
  VulkanHost& operator=(const VulkanHost&) = delete;

  gloam::BorrowedDevice borrowed() const;
  // Validation warnings and errors the viewer's messenger has seen, on its objects and on
  // Gloam's, from instance creation to instance destruction (so it outlives the host).
  static uint32_t validationMessages();
  bool validation() const { return validation_; }

  // (Re)creates the swapchain at the surface's current extent. Returns false while the
  // surface is 0x0 (minimised): nothing is created then, the caller waits.
  bool recreateSwapchain();
  bool hasSwapchain() const { return swapchain_ != VK_NULL_HANDLE; }

  template <typename T>
  void name(T handle, VkObjectType type, const std::string& n) const {
    setName(type, reinterpret_cast<uint64_t>(handle), n);
  }
  void beginLabel(VkCommandBuffer cmd, const char* label) const;
  void endLabel(VkCommandBuffer cmd) const;
  uint32_t memoryType(uint32_t bits, VkMemoryPropertyFlags want) const;
  // A one-off command buffer, submitted and waited for (ImGui's font upload).
  void submitOnce(const char* what, void (*fn)(VkCommandBuffer, void*), void* user);

  VkInstance instance = VK_NULL_HANDLE;
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;
  uint32_t family = 0;
  VkSurfaceKHR surface = VK_NULL_HANDLE;

  // Swapchain state (valid while hasSwapchain()).
  VkFormat format = VK_FORMAT_UNDEFINED;
  VkExtent2D extent{0, 0};
  uint32_t minImageCount = 2;
  std::vector<VkImage> images;
  std::vector<VkImageView> views;
  std::vector<VkFramebuffer> framebuffers;
  std::vector<VkSemaphore> rendered;  // per image: a present waits on its own semaphore
  bool transferSrc = false;           // swapchain images can be copied (screenshots)
  VkRenderPass uiPass = VK_NULL_HANDLE;
  VkSwapchainKHR swapchain() const { return swapchain_; }

  // Two frames in flight, as Gloam's Renderer has two frame slots (RendererOptions): the host
  // records frame k+1 while the GPU runs frame k, and waits only for frame k-1's fence.
  static constexpr uint32_t kFramesInFlight = 2;
  struct FrameSync {
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;        // signalled when the frame's submission completed
    VkSemaphore acquired = VK_NULL_HANDLE;  // its swapchain image is ready to be written
  };
  FrameSync frames[kFramesInFlight];
  VkCommandPool pool = VK_NULL_HANDLE;
  // Waits for every frame in flight (before a resize, a save or teardown).
  void waitFrames() const;
  VkDescriptorPool uiDescriptors = VK_NULL_HANDLE;

 private:
  void setName(VkObjectType type, uint64_t handle, const std::string& n) const;
  void destroySwapchainViews();
  void createRenderPass();

  GLFWwindow* window_;
  bool validation_;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
  uint32_t swapchainGeneration_ = 0;
  PFN_vkSetDebugUtilsObjectNameEXT setObjectName_ = nullptr;
  PFN_vkCmdBeginDebugUtilsLabelEXT beginLabel_ = nullptr;
  PFN_vkCmdEndDebugUtilsLabelEXT endLabel_ = nullptr;
};

}  // namespace viewer
