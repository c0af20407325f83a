#pragma once
// Helpers shared by the gpu layer's sources (not a public header).
#include <vulkan/vulkan_core.h>

#include <string>
#include <vector>

#include "heatnet/gpu/device.hpp"

namespace heatnet::gpu {

VkInstance create_vk_instance(bool validation, VkDebugUtilsMessengerCreateInfoEXT* messenger = nullptr);
std::vector<VkPhysicalDevice> physical_devices(VkInstance instance);
std::vector<std::string> device_extensions(VkPhysicalDevice physical);
uint32_t compute_queue_family(VkPhysicalDevice physical);
DeviceProfile read_profile(VkPhysicalDevice physical, bool force_staging);

}  // namespace heatnet::gpu
