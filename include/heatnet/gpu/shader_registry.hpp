#pragma once
// The SPIR-V of every shader variant, compiled at build time and linked into the library.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace heatnet::gpu {

struct ShaderCode {
  const char* name;  // "family/variant", as declared in shaders/<family>/shaders.cmake
  const uint32_t* code;
  std::size_t words;
};

std::span<const ShaderCode> all_shaders();
// Throws KernelMismatchError naming the shader when no variant of that name was built.
const ShaderCode& find_shader(std::string_view name);

}  // namespace heatnet::gpu
