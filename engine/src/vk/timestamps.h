#pragma once
#include <vulkan/vulkan.h>

#include <string>
#include <vector>

#include "gloam/frame.hpp"

namespace gloam::vk {

class Device;

// GPU timestamps around each timing scope (graph/executor.h states the rule). reset() is
// recorded at the start of the frame; read(), once the frame completed, resolves the
// durations in milliseconds, masked to the queue's timestampValidBits.
class Timestamps {
 public:
  Timestamps(Device& device, uint32_t maxPasses);
  ~Timestamps();
  Timestamps(const Timestamps&) = delete;
  Timestamps& operator=(const Timestamps&) = delete;

  void reset(VkCommandBuffer cmd);
  uint32_t begin(VkCommandBuffer cmd, const std::string& pass);
  void end(VkCommandBuffer cmd, uint32_t index);
  // Per-pass ms and the whole span (first begin to last end).
  std::vector<PassTiming> read(double* frameMs) const;
  bool supported() const { return pool_ != VK_NULL_HANDLE; }

 private:
  Device& device_;
  VkQueryPool pool_ = VK_NULL_HANDLE;
  uint32_t max_;
  std::vector<std::string> names_;
};

}  // namespace gloam::vk
