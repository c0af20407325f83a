#include "heatnet/gpu/kernel.hpp"

#include <algorithm>

#include "gpu/vk_check.hpp"
#include "heatnet/error.hpp"
#include "heatnet/gpu/device.hpp"
#include "heatnet/gpu/shader_registry.hpp"

namespace heatnet::gpu {

static VkDescriptorType descriptor_type(BindingType t) {
  switch (t) {
    case BindingType::StorageBuffer: return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    case BindingType::UniformBuffer: return VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    case BindingType::UniformTexel: return VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
    case BindingType::StorageTexel: return VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER;
  }
  return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
}

Kernel::Kernel(Device& device, std::string name, std::span<const uint32_t> spirv, SpecConstants specs)
    : device_(device), name_(std::move(name)), interface_(reflect_spirv(spirv, name_)) {
  const auto& profile = device.profile();
  if (interface_.push_constant_bytes > profile.max_push_constants)
    throw KernelMismatchError("shader '" + name_ + "' declares " +
                              std::to_string(interface_.push_constant_bytes) +
                              " bytes of push constants; the device allows " +
                              std::to_string(profile.max_push_constants));
  std::sort(specs.begin(), specs.end());
  for (const auto& s : specs) {
    bool known = std::any_of(interface_.spec_constants.begin(), interface_.spec_constants.end(),
                             [&](auto& c) { return c.id == s.id; });
    if (!known)
      throw KernelMismatchError("shader '" + name_ + "' has no specialization constant with id " +
                                std::to_string(s.id));
  }
  for (int a = 0; a < 3; ++a) {
    local_size_[a] = interface_.local_size[a];
    for (const auto& s : specs)
      if (s.id == interface_.local_size_id[a]) local_size_[a] = s.bits;
  }
  uint64_t invocations = uint64_t(local_size_[0]) * local_size_[1] * local_size_[2];
  if (invocations > profile.max_workgroup_invocations)
    throw KernelMismatchError("kernel '" + name_ + "': workgroup of " + std::to_string(invocations) +
                              " invocations exceeds the device's " +
                              std::to_string(profile.max_workgroup_invocations));

  VkDevice dev = device.handle();
  std::vector<VkDescriptorSetLayoutBinding> bindings;
  for (const auto& b : interface_.bindings) {
    VkDescriptorSetLayoutBinding l{};
    l.binding = b.binding;
    l.descriptorType = descriptor_type(b.type);
    l.descriptorCount = 1;
    l.stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
    bindings.push_back(l);
  }
  VkDescriptorSetLayoutCreateInfo set{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  set.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
  set.bindingCount = static_cast<uint32_t>(bindings.size());
  set.pBindings = bindings.data();
  VkShaderModule module = VK_NULL_HANDLE;
  try {
    HEATNET_VK_CHECK(vkCreateDescriptorSetLayout(dev, &set, nullptr, &set_layout_));
    VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, interface_.push_constant_bytes};
    VkPipelineLayoutCreateInfo layout{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layout.setLayoutCount = 1;
    layout.pSetLayouts = &set_layout_;
    layout.pushConstantRangeCount = interface_.push_constant_bytes ? 1 : 0;
    layout.pPushConstantRanges = &range;
    HEATNET_VK_CHECK(vkCreatePipelineLayout(dev, &layout, nullptr, &layout_));

    VkShaderModuleCreateInfo sm{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    sm.codeSize = spirv.size() * sizeof(uint32_t);
    sm.pCode = spirv.data();
    HEATNET_VK_CHECK(vkCreateShaderModule(dev, &sm, nullptr, &module));

    std::vector<VkSpecializationMapEntry> entries;
    std::vector<uint32_t> data;
    for (const auto& s : specs) {
      entries.push_back({s.id, static_cast<uint32_t>(data.size() * 4), 4});
      data.push_back(s.bits);
    }
    VkSpecializationInfo spec{static_cast<uint32_t>(entries.size()), entries.data(), data.size() * 4,
                              data.data()};
    VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    info.stage.module = module;
    info.stage.pName = "main";
    info.stage.pSpecializationInfo = entries.empty() ? nullptr : &spec;
    info.layout = layout_;
    HEATNET_VK_CHECK(vkCreateComputePipelines(dev, device.pipeline_cache(), 1, &info, nullptr, &pipeline_));
    vkDestroyShaderModule(dev, module, nullptr);
  } catch (...) {
    if (module) vkDestroyShaderModule(dev, module, nullptr);
    destroy();
    throw;
  }
}

Kernel::~Kernel() { destroy(); }

void Kernel::destroy() {
  VkDevice dev = device_.handle();
  if (pipeline_) vkDestroyPipeline(dev, pipeline_, nullptr);
  if (layout_) vkDestroyPipelineLayout(dev, layout_, nullptr);
  if (set_layout_) vkDestroyDescriptorSetLayout(dev, set_layout_, nullptr);
  pipeline_ = VK_NULL_HANDLE;
  layout_ = VK_NULL_HANDLE;
  set_layout_ = VK_NULL_HANDLE;
}

Kernel& KernelCache::get(std::string_view shader, const SpecConstants& specs) {
  SpecConstants sorted = specs;
  std::sort(sorted.begin(), sorted.end());
  std::lock_guard lock(mutex_);
  auto key = std::pair(std::string(shader), sorted);
  auto it = kernels_.find(key);
  if (it != kernels_.end()) return *it->second;
  const ShaderCode& code = find_shader(shader);
  auto k = std::make_unique<Kernel>(device_, std::string(shader), std::span(code.code, code.words), sorted);
  return *kernels_.emplace(std::move(key), std::move(k)).first->second;
}

size_t KernelCache::size() const {
  std::lock_guard lock(mutex_);
  return kernels_.size();
}

Kernel& kernel(std::string_view shader, const SpecConstants& specs) {
  return Device::global().kernels().get(shader, specs);
}

const ShaderCode& find_shader(std::string_view name) {
  for (const auto& s : all_shaders())
    if (name == s.name) return s;
  throw KernelMismatchError("no shader named '" + std::string(name) +
                            "' was built (see shaders/*/shaders.cmake)");
}

}  // namespace heatnet::gpu
