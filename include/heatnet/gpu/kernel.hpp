#pragma once
// A Kernel is one compute pipeline: a shader variant plus specialization constants, with the
// descriptor layout (push descriptors) and push-constant range its SPIR-V declares.
// Kernels are made once and cached by (shader name, constants) in the device's KernelCache.
#include <vulkan/vulkan_core.h>

#include <array>
#include <bit>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "heatnet/gpu/spirv_reflect.hpp"

namespace heatnet::gpu {

class Device;

struct SpecConstant {
  uint32_t id = 0;
  uint32_t bits = 0;  // int, uint or bool value, or a float's bits
  static SpecConstant u32(uint32_t id, uint32_t v) { return {id, v}; }
  static SpecConstant i32(uint32_t id, int32_t v) { return {id, std::bit_cast<uint32_t>(v)}; }
  static SpecConstant f32(uint32_t id, float v) { return {id, std::bit_cast<uint32_t>(v)}; }
  auto operator<=>(const SpecConstant&) const = default;
};
using SpecConstants = std::vector<SpecConstant>;

class Kernel {
 public:
  Kernel(Device& device, std::string name, std::span<const uint32_t> spirv, SpecConstants specs);
  ~Kernel();
  Kernel(const Kernel&) = delete;
  Kernel& operator=(const Kernel&) = delete;

  const std::string& name() const { return name_; }
  const ShaderInterface& interface() const { return interface_; }
  // The workgroup size after specialization.
  const std::array<uint32_t, 3>& local_size() const { return local_size_; }

  VkPipeline pipeline() const { return pipeline_; }
  VkPipelineLayout layout() const { return layout_; }

 private:
  void destroy();

  Device& device_;
  std::string name_;
  ShaderInterface interface_;
  std::array<uint32_t, 3> local_size_{1, 1, 1};
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
};

class KernelCache {
 public:
  explicit KernelCache(Device& device) : device_(device) {}
  // The kernel for a built-in shader variant (see shaders/*/shaders.cmake) and constants.
  Kernel& get(std::string_view shader, const SpecConstants& specs = {});
  size_t size() const;

 private:
  Device& device_;
  mutable std::mutex mutex_;
  std::map<std::pair<std::string, SpecConstants>, std::unique_ptr<Kernel>, std::less<>> kernels_;
};

// Shorthand for Device::global().kernels().get(...).
Kernel& kernel(std::string_view shader, const SpecConstants& specs = {});

}  // namespace heatnet::gpu
