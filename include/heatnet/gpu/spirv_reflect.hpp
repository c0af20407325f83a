#pragma once
// What a compute shader expects from its caller, read from its SPIR-V: descriptor bindings
// (type and access), push-constant size, workgroup size and specialization constants.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace heatnet::gpu {

enum class BindingType : uint8_t { StorageBuffer, UniformBuffer, UniformTexel, StorageTexel };
const char* binding_type_name(BindingType type);

struct BindingInfo {
  uint32_t binding = 0;
  BindingType type = BindingType::StorageBuffer;
  bool reads = true;
  bool writes = true;
  std::string name;  // the GLSL variable or block name, for error messages
};

struct SpecConstantInfo {
  uint32_t id = 0;
  uint32_t default_value = 0;  // the bits of the default
};

struct ShaderInterface {
  std::vector<BindingInfo> bindings;  // set 0, sorted by binding number
  uint32_t push_constant_bytes = 0;
  uint32_t local_size[3] = {1, 1, 1};
  // Spec-constant ids that set the workgroup size (local_size_x_id), or UINT32_MAX if fixed.
  uint32_t local_size_id[3] = {UINT32_MAX, UINT32_MAX, UINT32_MAX};
  std::vector<SpecConstantInfo> spec_constants;
};

// Throws KernelMismatchError (naming `name`) for SPIR-V heatnet cannot bind: more than one
// descriptor set, unsupported descriptor kinds, malformed code.
ShaderInterface reflect_spirv(std::span<const uint32_t> words, const std::string& name);

}  // namespace heatnet::gpu
