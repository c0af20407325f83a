// The Device: instance (with validation under HEATNET_VALIDATE=1), device choice, logical
// device with the features kernels use, one compute queue and the device-wide timeline.
#include "heatnet/gpu/device.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>

#include "gpu/device_internal.hpp"
#include "gpu/vk_check.hpp"
#include "heatnet/error.hpp"
#include "heatnet/gpu/allocator.hpp"
#include "heatnet/gpu/kernel.hpp"
#include "heatnet/gpu/stream.hpp"

namespace heatnet::gpu {

static const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

static bool env_flag(const char* name) {
  const char* v = std::getenv(name);
  return v && *v && std::strcmp(v, "0") != 0;
}

DeviceOptions DeviceOptions::from_environment() {
  DeviceOptions o;
  if (const char* d = std::getenv("HEATNET_DEVICE")) o.selection = d;
  o.validation = env_flag("HEATNET_VALIDATE");
  o.profile = env_flag("HEATNET_PROFILE");
  o.force_staging = env_flag("HEATNET_FORCE_STAGING");
  o.poison = env_flag("HEATNET_POISON");
  return o;
}

static VKAPI_ATTR VkBool32 VKAPI_CALL on_validation_message(
    VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT,
    const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
  std::string text = severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT ? "error: " : "warning: ";
  text += data->pMessage ? data->pMessage : "(no message)";
  if (user) static_cast<Device*>(user)->record_validation_message(std::move(text));
  else std::fprintf(stderr, "heatnet: validation %s\n", text.c_str());
  return VK_FALSE;
}

VkInstance create_vk_instance(bool validation, VkDebugUtilsMessengerCreateInfoEXT* messenger) {
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "heatnet";
  app.pEngineName = "heatnet";
  app.apiVersion = VK_API_VERSION_1_2;
  std::vector<const char*> layers, extensions;
  if (validation) {
    uint32_t count = 0;
    HEATNET_VK_CHECK(vkEnumerateInstanceLayerProperties(&count, nullptr));
    std::vector<VkLayerProperties> available(count);
    HEATNET_VK_CHECK(vkEnumerateInstanceLayerProperties(&count, available.data()));
    bool found = false;
    for (const auto& l : available) found |= std::strcmp(l.layerName, kValidationLayer) == 0;
    if (!found)
      throw VulkanError(
          "HEATNET_VALIDATE=1 but VK_LAYER_KHRONOS_validation is not installed "
          "(Debian: apt-get install vulkan-validationlayers)");
    layers.push_back(kValidationLayer);
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  }
  VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  info.pApplicationInfo = &app;
  info.enabledLayerCount = static_cast<uint32_t>(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  if (validation && messenger) info.pNext = messenger;  // also catches create/destroy messages
  VkInstance instance = VK_NULL_HANDLE;
  VkResult r = vkCreateInstance(&info, nullptr, &instance);
  if (r == VK_ERROR_INCOMPATIBLE_DRIVER || r == VK_ERROR_INITIALIZATION_FAILED)
    throw NoDeviceError(std::string("no Vulkan driver could be loaded (") + result_name(r) +
                        " from vkCreateInstance): install mesa-vulkan-drivers or a GPU driver");
  HEATNET_VK_CHECK(r);
  return instance;
}

Device::Device(const DeviceOptions& options) : options_(options) {
  try {
    create_instance();
    pick_physical_device();
    profile_ = read_profile(physical_, options_.force_staging);
    create_logical_device();
    allocator_ = std::make_unique<Allocator>(*this);
    kernels_ = std::make_unique<KernelCache>(*this);
    stream_ = std::make_unique<Stream>(*this);
  } catch (...) {
    release();
    throw;
  }
}

Device::~Device() { release(); }

void Device::release() {
  if (device_) vkDeviceWaitIdle(device_);
  stream_.reset();
  kernels_.reset();
  allocator_.reset();
  if (timeline_) vkDestroySemaphore(device_, timeline_, nullptr);
  if (pipeline_cache_) vkDestroyPipelineCache(device_, pipeline_cache_, nullptr);
  if (device_) vkDestroyDevice(device_, nullptr);
  if (messenger_) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance_, messenger_, nullptr);
  }
  if (instance_) vkDestroyInstance(instance_, nullptr);
  timeline_ = VK_NULL_HANDLE;
  pipeline_cache_ = VK_NULL_HANDLE;
  device_ = VK_NULL_HANDLE;
  messenger_ = VK_NULL_HANDLE;
  instance_ = VK_NULL_HANDLE;
  if (options_.validation && !messages_.empty()) {
    for (const auto& m : messages_) std::fprintf(stderr, "heatnet: unreported validation %s\n", m.c_str());
  }
}

static std::unique_ptr<Device> g_device;
static std::once_flag g_device_once;

Device& Device::global() {
  std::call_once(g_device_once, [] { g_device = std::make_unique<Device>(DeviceOptions::from_environment()); });
  return *g_device;
}

Device* Device::global_if_created() { return g_device.get(); }

void Device::release_global() noexcept {
  if (!g_device) return;
  try {
    g_device->stream().sync();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "heatnet: at exit: %s\n", e.what());
  }
  g_device.reset();
}

void Device::create_instance() {
  VkDebugUtilsMessengerCreateInfoEXT messenger{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  messenger.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                              VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  messenger.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                          VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  messenger.pfnUserCallback = on_validation_message;
  messenger.pUserData = this;
  instance_ = create_vk_instance(options_.validation, &messenger);
  if (options_.validation) {
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
    if (!create) throw VulkanError("validation requested but vkCreateDebugUtilsMessengerEXT is missing");
    HEATNET_VK_CHECK(create(instance_, &messenger, nullptr, &messenger_));
  }
}

void Device::pick_physical_device() {
  auto devices = physical_devices(instance_);
  std::vector<DeviceCandidate> candidates;
  for (uint32_t i = 0; i < devices.size(); ++i) {
    VkPhysicalDeviceProperties p;
    vkGetPhysicalDeviceProperties(devices[i], &p);
    candidates.push_back({i, p.deviceName, p.deviceType});
  }
  physical_ = devices[choose_device(candidates, options_.selection)];
}

void Device::create_logical_device() {
  if (!profile_.push_descriptors)
    throw NoDeviceError("device '" + profile_.name + "' lacks VK_KHR_push_descriptor, which heatnet needs");
  queue_family_ = compute_queue_family(physical_);
  if (queue_family_ == UINT32_MAX) throw NoDeviceError("device '" + profile_.name + "' has no compute queue");

  auto available = device_extensions(physical_);
  auto has = [&](const char* e) { return std::find(available.begin(), available.end(), e) != available.end(); };
  std::vector<const char*> extensions{VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME};
  VkPhysicalDeviceShaderAtomicFloatFeaturesEXT atomic_float{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_ATOMIC_FLOAT_FEATURES_EXT};
  VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  VkPhysicalDeviceVulkan11Features f11{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_FEATURES};
  f11.pNext = &f12;
  f12.timelineSemaphore = VK_TRUE;
  f12.shaderFloat16 = profile_.fp16_arithmetic;
  f11.storageBuffer16BitAccess = profile_.storage_16bit;
  if (profile_.float_atomic_add && has(VK_EXT_SHADER_ATOMIC_FLOAT_EXTENSION_NAME)) {
    extensions.push_back(VK_EXT_SHADER_ATOMIC_FLOAT_EXTENSION_NAME);
    atomic_float.shaderBufferFloat32AtomicAdd = VK_TRUE;
    f12.pNext = &atomic_float;
  }
  VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  features.pNext = &f11;
  features.features.shaderInt64 = profile_.int64;

  float priority = 1.0f;
  VkDeviceQueueCreateInfo queue{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queue.queueFamilyIndex = queue_family_;
  queue.queueCount = 1;
  queue.pQueuePriorities = &priority;
  VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  info.pNext = &features;
  info.queueCreateInfoCount = 1;
  info.pQueueCreateInfos = &queue;
  info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  HEATNET_VK_CHECK(vkCreateDevice(physical_, &info, nullptr, &device_));
  for (const char* e : extensions) enabled_extensions_.emplace_back(e);
  vkGetDeviceQueue(device_, queue_family_, 0, &queue_);

  push_descriptor_ = reinterpret_cast<PFN_vkCmdPushDescriptorSetKHR>(
      vkGetDeviceProcAddr(device_, "vkCmdPushDescriptorSetKHR"));
  if (!push_descriptor_) throw NoDeviceError("vkCmdPushDescriptorSetKHR not found");

  VkPipelineCacheCreateInfo cache{VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO};
  HEATNET_VK_CHECK(vkCreatePipelineCache(device_, &cache, nullptr, &pipeline_cache_));

  VkSemaphoreTypeCreateInfo type{VK_STRUCTURE_TYPE_SEMAPHORE_TYPE_CREATE_INFO};
  type.semaphoreType = VK_SEMAPHORE_TYPE_TIMELINE;
  type.initialValue = 0;
  VkSemaphoreCreateInfo sem{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
  sem.pNext = &type;
  HEATNET_VK_CHECK(vkCreateSemaphore(device_, &sem, nullptr, &timeline_));
}

uint64_t Device::completed_serial() const {
  uint64_t value = 0;
  HEATNET_VK_CHECK(vkGetSemaphoreCounterValue(device_, timeline_, &value));
  return value;
}

void Device::wait_serial(uint64_t serial) const {
  VkSemaphoreWaitInfo info{VK_STRUCTURE_TYPE_SEMAPHORE_WAIT_INFO};
  info.semaphoreCount = 1;
  info.pSemaphores = &timeline_;
  info.pValues = &serial;
  HEATNET_VK_CHECK(vkWaitSemaphores(device_, &info, UINT64_MAX));
}

void Device::record_validation_message(std::string message) {
  std::lock_guard lock(messages_mutex_);
  messages_.push_back(std::move(message));
  ++messages_total_;
}

size_t Device::validation_message_count() {
  std::lock_guard lock(messages_mutex_);
  return messages_total_;
}

void Device::check_validation() {
  std::vector<std::string> pending;
  {
    std::lock_guard lock(messages_mutex_);
    pending.swap(messages_);
  }
  if (pending.empty()) return;
  std::string text = std::to_string(pending.size()) + " Vulkan validation message(s):";
  for (const auto& m : pending) text += "\n  " + m;
  throw ValidationError(text);
}

}  // namespace heatnet::gpu
