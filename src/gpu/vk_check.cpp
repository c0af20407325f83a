#include "gpu/vk_check.hpp"

#include <string>

#include "heatnet/error.hpp"

namespace heatnet::gpu {

const char* result_name(VkResult result) {
  switch (result) {
#define HEATNET_RESULT(r) \
  case r:                 \
    return #r;
    HEATNET_RESULT(VK_SUCCESS)
    HEATNET_RESULT(VK_NOT_READY)
    HEATNET_RESULT(VK_TIMEOUT)
    HEATNET_RESULT(VK_EVENT_SET)
    HEATNET_RESULT(VK_EVENT_RESET)
    HEATNET_RESULT(VK_INCOMPLETE)
    HEATNET_RESULT(VK_ERROR_OUT_OF_HOST_MEMORY)
    HEATNET_RESULT(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    HEATNET_RESULT(VK_ERROR_INITIALIZATION_FAILED)
    HEATNET_RESULT(VK_ERROR_DEVICE_LOST)
    HEATNET_RESULT(VK_ERROR_MEMORY_MAP_FAILED)
    HEATNET_RESULT(VK_ERROR_LAYER_NOT_PRESENT)
    HEATNET_RESULT(VK_ERROR_EXTENSION_NOT_PRESENT)
    HEATNET_RESULT(VK_ERROR_FEATURE_NOT_PRESENT)
    HEATNET_RESULT(VK_ERROR_INCOMPATIBLE_DRIVER)
    HEATNET_RESULT(VK_ERROR_TOO_MANY_OBJECTS)
    HEATNET_RESULT(VK_ERROR_FORMAT_NOT_SUPPORTED)
    HEATNET_RESULT(VK_ERROR_FRAGMENTED_POOL)
    HEATNET_RESULT(VK_ERROR_UNKNOWN)
    HEATNET_RESULT(VK_ERROR_OUT_OF_POOL_MEMORY)
    HEATNET_RESULT(VK_ERROR_INVALID_EXTERNAL_HANDLE)
    HEATNET_RESULT(VK_ERROR_FRAGMENTATION)
    HEATNET_RESULT(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS)
    HEATNET_RESULT(VK_PIPELINE_COMPILE_REQUIRED)
#undef HEATNET_RESULT
    default:
      return "VkResult(unknown)";
  }
}

void throw_vk_error(VkResult result, const char* call, const char* file, int line) {
  std::string where = std::string(result_name(result)) + " from " + call + " at " + file + ":" +
                      std::to_string(line);
  switch (result) {
    case VK_ERROR_DEVICE_LOST:
      throw DeviceLostError("Vulkan device lost (" + where +
                            "): the driver reset the GPU; a kernel may have run too long or "
                            "read out of bounds");
    case VK_ERROR_OUT_OF_DEVICE_MEMORY:
    case VK_ERROR_OUT_OF_HOST_MEMORY:
      throw OutOfMemoryError("out of memory (" + where +
                             "): use a smaller batch or crop, or free other GPU work");
    default:
      throw VulkanError("Vulkan call failed: " + where);
  }
}

}  // namespace heatnet::gpu
