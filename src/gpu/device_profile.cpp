// Reading a physical device's limits and features into a DeviceProfile, enumerating devices,
// and choosing one from HEATNET_DEVICE.
#include <algorithm>
#include <cctype>
#include <cstring>
#include <string>
#include <vector>

#include "gpu/device_internal.hpp"
#include "gpu/vk_check.hpp"
#include "heatnet/error.hpp"
#include "heatnet/gpu/device.hpp"

namespace heatnet::gpu {

const char* device_type_name(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "cpu";
    default: return "other";
  }
}

static int type_rank(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 3;
    default: return 4;
  }
}

static std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

uint32_t choose_device(const std::vector<DeviceCandidate>& candidates, const std::string& spec) {
  auto list = [&] {
    std::string s;
    for (const auto& c : candidates)
      s += (s.empty() ? "" : ", ") + std::to_string(c.index) + ": " + c.name + " (" +
           device_type_name(c.type) + ")";
    return s.empty() ? std::string("none") : s;
  };
  if (candidates.empty())
    throw NoDeviceError(
        "no Vulkan device found: install a driver (on CPU-only machines: mesa-vulkan-drivers "
        "for lavapipe)");
  if (spec.empty()) {
    auto best = std::min_element(candidates.begin(), candidates.end(), [](auto& a, auto& b) {
      return std::pair(type_rank(a.type), a.index) < std::pair(type_rank(b.type), b.index);
    });
    return best->index;
  }
  bool numeric = std::all_of(spec.begin(), spec.end(), [](unsigned char c) { return std::isdigit(c); });
  if (numeric) {
    uint32_t index = static_cast<uint32_t>(std::stoul(spec));
    for (const auto& c : candidates)
      if (c.index == index) return index;
    throw NoDeviceError("HEATNET_DEVICE=" + spec + ": no device with that index (devices: " +
                        list() + ")");
  }
  for (const auto& c : candidates)
    if (lower(c.name).find(lower(spec)) != std::string::npos) return c.index;
  throw NoDeviceError("HEATNET_DEVICE=" + spec + ": no device name contains it (devices: " +
                      list() + ")");
}

std::vector<std::string> device_extensions(VkPhysicalDevice physical) {
  uint32_t count = 0;
  HEATNET_VK_CHECK(vkEnumerateDeviceExtensionProperties(physical, nullptr, &count, nullptr));
  std::vector<VkExtensionProperties> props(count);
  HEATNET_VK_CHECK(vkEnumerateDeviceExtensionProperties(physical, nullptr, &count, props.data()));
  std::vector<std::string> names;
  for (const auto& p : props) names.emplace_back(p.extensionName);
  return names;
}

static bool has(const std::vector<std::string>& list, const char* name) {
  return std::find(list.begin(), list.end(), name) != list.end();
}

DeviceProfile read_profile(VkPhysicalDevice physical, bool force_staging) {
  auto extensions = device_extensions(physical);
  VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
  VkPhysicalDeviceSubgroupProperties subgroup{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES};
  subgroup.pNext = &driver;
  VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
  props.pNext = &subgroup;
  vkGetPhysicalDeviceProperties2(physical, &props);

  VkPhysicalDeviceShaderAtomicFloatFeaturesEXT atomic_float{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_ATOMIC_FLOAT_FEATURES_EXT};
  VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  VkPhysicalDeviceVulkan11Features f11{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_FEATURES};
  f11.pNext = &f12;
  bool has_atomic_float = has(extensions, VK_EXT_SHADER_ATOMIC_FLOAT_EXTENSION_NAME);
  if (has_atomic_float) f12.pNext = &atomic_float;
  VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  features.pNext = &f11;
  vkGetPhysicalDeviceFeatures2(physical, &features);

  const auto& p = props.properties;
  const auto& l = p.limits;
  DeviceProfile d;
  d.name = p.deviceName;
  d.driver = std::string(driver.driverName) + " (" + driver.driverInfo + ")";
  d.type = device_type_name(p.deviceType);
  d.vendor_id = p.vendorID;
  d.device_id = p.deviceID;
  d.api_version = p.apiVersion;
  d.is_cpu = p.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU;
  d.subgroup_size = subgroup.subgroupSize;
  d.max_shared_memory = l.maxComputeSharedMemorySize;
  d.max_workgroup_invocations = l.maxComputeWorkGroupInvocations;
  for (int i = 0; i < 3; ++i) {
    d.max_workgroup_size[i] = l.maxComputeWorkGroupSize[i];
    d.max_workgroup_count[i] = l.maxComputeWorkGroupCount[i];
  }
  d.max_storage_range = l.maxStorageBufferRange;
  d.max_uniform_range = l.maxUniformBufferRange;
  d.max_texel_elements = l.maxTexelBufferElements;
  d.max_push_constants = l.maxPushConstantsSize;
  d.storage_offset_alignment = l.minStorageBufferOffsetAlignment;
  d.uniform_offset_alignment = l.minUniformBufferOffsetAlignment;
  d.texel_offset_alignment = l.minTexelBufferOffsetAlignment;
  d.float_atomic_add = has_atomic_float && atomic_float.shaderBufferFloat32AtomicAdd;
  d.fp16_arithmetic = f12.shaderFloat16;
  d.storage_16bit = f11.storageBuffer16BitAccess;
  d.int64 = features.features.shaderInt64;
  d.cooperative_matrix = has(extensions, "VK_KHR_cooperative_matrix") ||
                         has(extensions, "VK_NV_cooperative_matrix");
  d.buffer_device_address = f12.bufferDeviceAddress;
  d.push_descriptors = has(extensions, VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME);

  uint32_t family = compute_queue_family(physical);
  uint32_t families = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical, &families, nullptr);
  std::vector<VkQueueFamilyProperties> qf(families);
  vkGetPhysicalDeviceQueueFamilyProperties(physical, &families, qf.data());
  if (family < families && qf[family].timestampValidBits > 0) d.timestamp_period_ns = l.timestampPeriod;

  VkPhysicalDeviceMemoryProperties memory;
  vkGetPhysicalDeviceMemoryProperties(physical, &memory);
  for (uint32_t h = 0; h < memory.memoryHeapCount; ++h)
    if (memory.memoryHeaps[h].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT)
      d.device_memory_bytes = std::max<uint64_t>(d.device_memory_bytes, memory.memoryHeaps[h].size);
  bool shared_kind = d.is_cpu || p.deviceType == VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU;
  constexpr VkMemoryPropertyFlags mappable = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT |
                                             VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT |
                                             VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  for (uint32_t t = 0; t < memory.memoryTypeCount; ++t)
    if ((memory.memoryTypes[t].propertyFlags & mappable) == mappable && shared_kind)
      d.unified_memory = !force_staging;
  return d;
}

uint32_t compute_queue_family(VkPhysicalDevice physical) {
  uint32_t count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical, &count, nullptr);
  std::vector<VkQueueFamilyProperties> families(count);
  vkGetPhysicalDeviceQueueFamilyProperties(physical, &count, families.data());
  // Prefer a compute family without graphics (async compute on GPUs); else any with compute.
  uint32_t any = UINT32_MAX;
  for (uint32_t i = 0; i < count; ++i) {
    if (!(families[i].queueFlags & VK_QUEUE_COMPUTE_BIT)) continue;
    if (!(families[i].queueFlags & VK_QUEUE_GRAPHICS_BIT)) return i;
    if (any == UINT32_MAX) any = i;
  }
  return any;
}

std::vector<VkPhysicalDevice> physical_devices(VkInstance instance) {
  uint32_t count = 0;
  HEATNET_VK_CHECK(vkEnumeratePhysicalDevices(instance, &count, nullptr));
  std::vector<VkPhysicalDevice> devices(count);
  HEATNET_VK_CHECK(vkEnumeratePhysicalDevices(instance, &count, devices.data()));
  return devices;
}

std::vector<DeviceProfile> enumerate_devices() {
  VkInstance instance = create_vk_instance(false);
  std::vector<DeviceProfile> out;
  try {
    for (VkPhysicalDevice physical : physical_devices(instance))
      out.push_back(read_profile(physical, false));
  } catch (...) {
    vkDestroyInstance(instance, nullptr);
    throw;
  }
  vkDestroyInstance(instance, nullptr);
  return out;
}

}  // namespace heatnet::gpu
