#pragma once
#include <vulkan/vulkan.h>

#include <string>
#include <string_view>

namespace gloam::vk {

std::string_view resultName(VkResult result);

// Throws gloam::Error "vkCall(object) failed: VK_ERROR_..." unless result is VK_SUCCESS.
// Always on, release builds included (DESIGN.md §5.6).
void check(VkResult result, std::string_view call, std::string_view object = {});

}  // namespace gloam::vk
