#include "vk/timestamps.h"

#include <algorithm>

#include "gloam/error.hpp"
#include "vk/check.h"
#include "vk/device.h"

namespace gloam::vk {

Timestamps::Timestamps(Device& device, uint32_t maxPasses) : device_(device), max_(maxPasses) {
  if (!device.timestampsSupported()) return;
  VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
  info.queryType = VK_QUERY_TYPE_TIMESTAMP;
  info.queryCount = maxPasses * 2;
  check(vkCreateQueryPool(device.handle(), &info, nullptr, &pool_), "vkCreateQueryPool",
        "gloam.timestamps");
  device.name(pool_, VK_OBJECT_TYPE_QUERY_POOL, "gloam.timestamps");
}

Timestamps::~Timestamps() {
  if (pool_) vkDestroyQueryPool(device_.handle(), pool_, nullptr);
}

void Timestamps::reset(VkCommandBuffer cmd) {
  names_.clear();
  if (pool_) vkCmdResetQueryPool(cmd, pool_, 0, max_ * 2);
}

uint32_t Timestamps::begin(VkCommandBuffer cmd, const std::string& pass) {
  if (!pool_) return 0;
  if (names_.size() >= max_)
    throw Error("Timestamps: more than " + std::to_string(max_) + " passes");
  uint32_t i = uint32_t(names_.size());
  names_.push_back(pass);
  vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, pool_, 2 * i);
  return i;
}

void Timestamps::end(VkCommandBuffer cmd, uint32_t index) {
  if (!pool_) return;
  vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, pool_, 2 * index + 1);
}

std::vector<PassTiming> Timestamps::read(double* frameMs) const {
  std::vector<PassTiming> out;
  if (frameMs) *frameMs = 0.0;
  if (!pool_ || names_.empty()) return out;
  std::vector<uint64_t> ticks(names_.size() * 2);
  check(vkGetQueryPoolResults(device_.handle(), pool_, 0, uint32_t(ticks.size()),
                              ticks.size() * sizeof(uint64_t), ticks.data(), sizeof(uint64_t),
                              VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
        "vkGetQueryPoolResults", "gloam.timestamps");
  const double toMs = device_.timestampPeriodNs() * 1e-6;
  // Only timestampValidBits of a value are meaningful; differences wrap at that width.
  const uint32_t bits = device_.timestampValidBits();
  const uint64_t mask = bits >= 64 ? ~0ull : (1ull << bits) - 1;
  auto span = [&](uint64_t a, uint64_t b) { return double((b - a) & mask) * toMs; };
  // A key timed in several runs (hoisted read-back copies) reports their sum, once.
  for (size_t i = 0; i < names_.size(); ++i) {
    const double ms = span(ticks[2 * i], ticks[2 * i + 1]);
    auto it = std::find_if(out.begin(), out.end(),
                           [&](const PassTiming& t) { return t.name == names_[i]; });
    if (it != out.end())
      it->ms += ms;
    else
      out.push_back({names_[i], ms});
  }
  if (frameMs) *frameMs = span(ticks.front(), ticks.back());
  return out;
}

}  // namespace gloam::vk
