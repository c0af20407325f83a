#pragma once
// VkResult checking for the gpu layer's sources (not a public header).
#include <vulkan/vulkan_core.h>

namespace heatnet::gpu {

const char* result_name(VkResult result);

// Throws the matching heatnet error (DeviceLostError, OutOfMemoryError, VulkanError) with
// the result's name, the call's text and file:line.
[[noreturn]] void throw_vk_error(VkResult result, const char* call, const char* file, int line);

}  // namespace heatnet::gpu

#define HEATNET_VK_CHECK(call)                                                         \
  do {                                                                                 \
    VkResult heatnet_vk_result_ = (call);                                              \
    if (heatnet_vk_result_ < 0)                                                        \
      ::heatnet::gpu::throw_vk_error(heatnet_vk_result_, #call, __FILE__, __LINE__);   \
  } while (0)
