#pragma once
// The Vulkan device heatnet computes on: instance, physical device choice, logical device,
// one compute queue, the DeviceProfile kernels read, and the validation-message sink.
#include <vulkan/vulkan_core.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace heatnet::gpu {

class Allocator;
class KernelCache;
class Stream;

// What kernels and the runtime need to know about a device, read once at start-up.
struct DeviceProfile {
  std::string name;
  std::string driver;        // driver name and version, e.g. "llvmpipe (Mesa 22.3.6)"
  std::string type;          // "discrete", "integrated", "virtual", "cpu", "other"
  uint32_t vendor_id = 0;
  uint32_t device_id = 0;
  uint32_t api_version = 0;
  bool is_cpu = false;       // software rasteriser (lavapipe): selects the CPU-device kernels
  bool unified_memory = false;  // device-local memory the host can map coherently: no staging
  uint64_t device_memory_bytes = 0;  // size of the largest device-local heap
  uint32_t subgroup_size = 0;
  uint32_t max_shared_memory = 0;
  uint32_t max_workgroup_invocations = 0;
  uint32_t max_workgroup_size[3] = {0, 0, 0};
  uint32_t max_workgroup_count[3] = {0, 0, 0};
  uint64_t max_storage_range = 0;    // maxStorageBufferRange: the largest range one binding sees
  uint64_t max_uniform_range = 0;
  uint64_t max_texel_elements = 0;   // maxTexelBufferElements
  uint32_t max_push_constants = 0;
  uint64_t storage_offset_alignment = 0;
  uint64_t uniform_offset_alignment = 0;  // minUniformBufferOffsetAlignment
  uint64_t texel_offset_alignment = 0;
  double timestamp_period_ns = 0;    // 0 when the queue has no timestamps
  bool float_atomic_add = false;     // VK_EXT_shader_atomic_float, shaderBufferFloat32AtomicAdd
  bool fp16_arithmetic = false;      // shaderFloat16
  bool storage_16bit = false;        // storageBuffer16BitAccess
  bool int64 = false;                // shaderInt64 (conv2d grad-weight stores 64-bit pairs on CPU devices)
  bool cooperative_matrix = false;   // VK_KHR_cooperative_matrix or VK_NV_cooperative_matrix
  bool buffer_device_address = false;
  bool push_descriptors = false;
};

// A physical device as enumeration sees it, before one is chosen.
struct DeviceCandidate {
  uint32_t index = 0;
  std::string name;
  VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
};

// Picks a device: `spec` is an index ("1") or a case-insensitive name substring ("llvmpipe");
// empty means the best type (discrete > integrated > virtual > CPU > other, lowest index first).
// Throws NoDeviceError naming every candidate when nothing matches.
uint32_t choose_device(const std::vector<DeviceCandidate>& candidates, const std::string& spec);

const char* device_type_name(VkPhysicalDeviceType type);

struct DeviceOptions {
  std::string selection;  // as HEATNET_DEVICE
  bool validation = false;
  bool profile = false;
  bool force_staging = false;  // HEATNET_FORCE_STAGING=1: never map device memory (tests the GPU path)
  bool poison = false;  // HEATNET_POISON=1: fill new device buffers with NaN so unwritten outputs show
  static DeviceOptions from_environment();  // HEATNET_DEVICE, HEATNET_VALIDATE, HEATNET_PROFILE
};

class Device {
 public:
  explicit Device(const DeviceOptions& options);
  ~Device();
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;

  // The process-wide device, created on first use from the environment.
  static Device& global();
  // The global device if something already created it, else null (never creates one).
  static Device* global_if_created();
  // Finishes the global device's recorded work and destroys it. Programs call this before
  // returning from main (the command does, on success and on error): left to static
  // destruction, the device would outlive the Vulkan layers' own statics and crash at exit.
  static void release_global() noexcept;

  const DeviceProfile& profile() const { return profile_; }
  bool validation_enabled() const { return options_.validation; }
  bool profiling_enabled() const { return options_.profile; }
  bool poison_enabled() const { return options_.poison; }

  VkInstance instance() const { return instance_; }
  VkPhysicalDevice physical() const { return physical_; }
  VkDevice handle() const { return device_; }
  VkQueue queue() const { return queue_; }
  uint32_t queue_family() const { return queue_family_; }
  VkPipelineCache pipeline_cache() const { return pipeline_cache_; }
  PFN_vkCmdPushDescriptorSetKHR push_descriptor_fn() const { return push_descriptor_; }

  Allocator& allocator() { return *allocator_; }
  KernelCache& kernels() { return *kernels_; }
  Stream& stream() { return *stream_; }

  // The device-wide timeline: every submit signals the next serial on one semaphore.
  VkSemaphore timeline() const { return timeline_; }
  uint64_t completed_serial() const;
  void wait_serial(uint64_t serial) const;

  // Validation messages (warnings and errors) recorded since the last call; throws
  // ValidationError listing them if there are any. Streams call it at every sync.
  void check_validation();
  size_t validation_message_count();
  void record_validation_message(std::string message);

 private:
  void create_instance();
  void pick_physical_device();
  void create_logical_device();
  void release();

  DeviceOptions options_;
  DeviceProfile profile_;
  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  uint32_t queue_family_ = 0;
  VkPipelineCache pipeline_cache_ = VK_NULL_HANDLE;
  PFN_vkCmdPushDescriptorSetKHR push_descriptor_ = nullptr;
  std::vector<std::string> enabled_extensions_;
  std::unique_ptr<Allocator> allocator_;
  std::unique_ptr<KernelCache> kernels_;
  std::unique_ptr<Stream> stream_;
  VkSemaphore timeline_ = VK_NULL_HANDLE;
  std::mutex messages_mutex_;
  std::vector<std::string> messages_;
  size_t messages_total_ = 0;
};

// Every Vulkan device on the machine with its profile, for `heatnet devices`.
std::vector<DeviceProfile> enumerate_devices();

}  // namespace heatnet::gpu
