#include "vk/check.h"

#include "gloam/error.hpp"

namespace gloam::vk {

std::string_view resultName(VkResult result) {
  switch (result) {
#define GLOAM_RESULT_CASE(r) \
  case r:                    \
    return #r;
    GLOAM_RESULT_CASE(VK_SUCCESS)
    GLOAM_RESULT_CASE(VK_NOT_READY)
    GLOAM_RESULT_CASE(VK_TIMEOUT)
    GLOAM_RESULT_CASE(VK_INCOMPLETE)
    GLOAM_RESULT_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
    GLOAM_RESULT_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    GLOAM_RESULT_CASE(VK_ERROR_INITIALIZATION_FAILED)
    GLOAM_RESULT_CASE(VK_ERROR_DEVICE_LOST)
    GLOAM_RESULT_CASE(VK_ERROR_MEMORY_MAP_FAILED)
    GLOAM_RESULT_CASE(VK_ERROR_LAYER_NOT_PRESENT)
    GLOAM_RESULT_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
    GLOAM_RESULT_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
    GLOAM_RESULT_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
    GLOAM_RESULT_CASE(VK_ERROR_TOO_MANY_OBJECTS)
    GLOAM_RESULT_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
    GLOAM_RESULT_CASE(VK_ERROR_FRAGMENTED_POOL)
    GLOAM_RESULT_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
    GLOAM_RESULT_CASE(VK_ERROR_UNKNOWN)
#undef GLOAM_RESULT_CASE
    default:
      return "VkResult(unknown)";
  }
}

void check(VkResult result, std::string_view call, std::string_view object) {
  if (result == VK_SUCCESS) return;
  std::string msg(call);
  if (!object.empty()) {
    msg += "('";
    msg += object;
    msg += "')";
  }
  msg += " failed: ";
  msg += resultName(result);
  msg += " (" + std::to_string(int(result)) + ")";
  throw Error(msg);
}

}  // namespace gloam::vk
