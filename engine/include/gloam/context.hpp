#pragma once
#include <vulkan/vulkan.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "gloam/settings.hpp"

namespace gloam {

struct GpuScene;
class Scene;

enum class MessageSeverity { Info, Warning, Error };

struct ValidationMessage {
  MessageSeverity severity = MessageSeverity::Info;
  std::string vuid;  // the message ID name, e.g. "VUID-vkCmdDraw-None-02859" or "SYNC-HAZARD-..."
  std::string text;
};

struct ContextOptions {
  // Enable VK_LAYER_KHRONOS_validation with synchronization validation. Also switched on by
  // the environment variable GLOAM_VALIDATION=1. Creation fails if the layer is missing.
  bool validation = false;
  // Pick the first device whose name contains this substring (case-insensitive). Empty:
  // the environment variable GLOAM_DEVICE, else the first discrete, integrated, then CPU.
  std::string deviceName;
  // Receives every warning and error the validation layer reports (the CLI prints them
  // with their VUID). Called from the driver's thread; keep it short.
  std::function<void(const ValidationMessage&)> onMessage;
  // On a CPU device (lavapipe) the device's memory and the rasterizer's per-frame bins live
  // in this process's heap. glibc gives freed memory at the top of its heap back to the
  // system once more than 128 KiB are free there, so every frame faults those pages in again:
  // on the courtyard at 640x360 that was two thirds of the G-buffer pass (docs/embedding.md,
  // "A CPU device's heap"). With this set and a CPU device, creating the context raises
  // glibc's trim threshold to 256 MiB (mallopt(M_TRIM_THRESHOLD), process-wide; it also
  // fixes glibc's mmap threshold at its 128 KiB default). No effect on other devices or other
  // C libraries. A host that tunes its allocator itself sets it false; the environment
  // variable GLOAM_KEEP_HOST_HEAP=0 does the same.
  bool keepHostHeap = true;
};

// Handles a host application owns and lends to Gloam. Gloam never destroys them.
// The device must be Vulkan 1.3 with dynamicRendering, synchronization2, maintenance4 and
// (Vulkan 1.2) timelineSemaphore enabled (see docs/embedding.md); createHeadless() enables
// exactly these.
struct BorrowedDevice {
  VkInstance instance = VK_NULL_HANDLE;
  VkPhysicalDevice physicalDevice = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;  // must support graphics + compute
  uint32_t queueFamilyIndex = 0;
  bool debugUtilsEnabled = false;  // the host enabled VK_EXT_debug_utils on its instance
};

namespace vk {
class Device;
}
struct DeviceLimits;

class Context {
 public:
  static std::shared_ptr<Context> createHeadless(const ContextOptions& options = {});
  static std::shared_ptr<Context> borrow(const BorrowedDevice& host,
                                         const ContextOptions& options = {});
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  const std::string& deviceName() const;
  const std::string& driverInfo() const;
  bool validationEnabled() const;
  // Whether creating this context raised glibc's trim threshold (ContextOptions::keepHostHeap).
  bool hostHeapKept() const;
  bool ownsDevice() const;
  // Validation warnings and errors seen so far (tests assert this stays 0).
  uint32_t validationMessageCount() const;
  std::vector<ValidationMessage> validationMessages() const;

  // The device limits frames are planned against (planFrame).
  DeviceLimits limits() const;

  // The VkPipelineCache every pipeline goes through. loadPipelineCache() seeds it with bytes
  // pipelineCacheData() returned earlier (a file the host or `--pipeline-cache F` names);
  // data from another device or driver is ignored and the reason returned (empty: loaded).
  std::string loadPipelineCache(const std::vector<uint8_t>& data);
  std::vector<uint8_t> pipelineCacheData() const;

  vk::Device& device();  // the thin Vulkan layer, for engine code

  // The GPU copy of `scene` that every Renderer (view) of this context draws, for engine
  // code: uploaded when a scene is first drawn or its structure changed (GpuScene::matches),
  // freed with the last view that holds it. `uploaded`: whether this call uploaded it. Views
  // of one scene record on one thread and submit in recording order to one queue
  // (docs/embedding.md). `textures`: how its mips are built; views that draw one scene with
  // different TextureSettings each upload it again when they differ from the last upload.
  std::shared_ptr<GpuScene> gpuScene(const Scene& scene, bool* uploaded = nullptr,
                                     const TextureSettings& textures = {});

 private:
  Context();
  struct State;
  std::unique_ptr<State> state_;
  std::unique_ptr<vk::Device> device_;
};

}  // namespace gloam
