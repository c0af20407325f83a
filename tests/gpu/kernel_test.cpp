// Kernels: SPIR-V reflection, specialization constants, the cache, and refusal of dispatches
// that do not match the shader.
#include <catch2/catch.hpp>

#include <array>

#include "heatnet/error.hpp"
#include "heatnet/gpu/device.hpp"
#include "heatnet/gpu/kernel.hpp"
#include "heatnet/gpu/shader_registry.hpp"
#include "heatnet/gpu/stream.hpp"
#include "heatnet/tensor/tensor.hpp"

using namespace heatnet;
using namespace heatnet::gpu;
using Catch::Matchers::Contains;

TEST_CASE("reflection reads bindings, access, push-constant size and workgroup size") {
  const ShaderCode& code = find_shader("runtime/copy_words");
  ShaderInterface in = reflect_spirv(std::span(code.code, code.words), code.name);
  REQUIRE(in.bindings.size() == 2);
  CHECK(in.bindings[0].type == BindingType::StorageBuffer);
  CHECK(in.bindings[0].reads);
  CHECK_FALSE(in.bindings[0].writes);
  CHECK(in.bindings[1].writes);
  CHECK_FALSE(in.bindings[1].reads);
  CHECK(in.push_constant_bytes == 4);
  CHECK(in.local_size[0] == 256);

  const ShaderCode& texel = find_shader("runtime/scale_texel");
  ShaderInterface t = reflect_spirv(std::span(texel.code, texel.words), texel.name);
  REQUIRE(t.bindings.size() == 2);
  CHECK(t.bindings[0].type == BindingType::UniformTexel);
  CHECK_FALSE(t.bindings[0].writes);
  CHECK(t.push_constant_bytes == 8);

  const ShaderCode& spec = find_shader("runtime/fill_index");
  ShaderInterface s = reflect_spirv(std::span(spec.code, spec.words), spec.name);
  CHECK(s.local_size_id[0] == 0);
  REQUIRE(s.spec_constants.size() == 3);
}

TEST_CASE("reflection refuses code that is not SPIR-V") {
  std::vector<uint32_t> junk{1, 2, 3, 4, 5, 6};
  REQUIRE_THROWS_AS(reflect_spirv(junk, "junk"), KernelMismatchError);
}

namespace {
struct PushAdd {
  uint32_t count, value;
};
struct PushTooBig {
  uint32_t count, value, extra;
};
}  // namespace

TEST_CASE("a dispatch whose binding count does not match the shader is refused") {
  Device& device = Device::global();
  Kernel& add = device.kernels().get("runtime/add_scalar");
  Tensor a = Tensor::zeros({64}, DType::I32), b = Tensor::zeros({64}, DType::I32);
  uint64_t before = device.stream().stats().dispatches;
  REQUIRE_THROWS_WITH(device.stream().dispatch(add, {a.span(), b.span()}, PushAdd{64, 1}, {1, 1, 1}),
                      Contains("runtime/add_scalar") && Contains("1 bindings") && Contains("gave 2"));
  REQUIRE_THROWS_AS(device.stream().dispatch(add, {}, PushAdd{64, 1}, {1, 1, 1}), KernelMismatchError);
  CHECK(device.stream().stats().dispatches == before);  // nothing was recorded
}

TEST_CASE("a dispatch whose push constants do not match the shader's block is refused") {
  Device& device = Device::global();
  Kernel& add = device.kernels().get("runtime/add_scalar");
  Tensor a = Tensor::zeros({64}, DType::I32);
  REQUIRE_THROWS_WITH(device.stream().dispatch(add, {a.span()}, PushTooBig{64, 1, 0}, {1, 1, 1}),
                      Contains("push-constant block is 8 bytes") && Contains("gave 12"));
  REQUIRE_THROWS_AS(device.stream().dispatch(add, {a.span()}, {1, 1, 1}), KernelMismatchError);
}

TEST_CASE("a uniform-buffer binding off the device's uniform offset alignment is refused") {
  Device& device = Device::global();
  // The padded x pass's taps are a uniform block of 256 vec4s (binding 1).
  Kernel& k = device.kernels().get("image_filters/filter_x_quads_padded");
  const uint64_t align = device.profile().uniform_offset_alignment, storage = device.profile().storage_offset_alignment;
  REQUIRE(align >= 4);
  // Where uniform bindings need more than storage ones (many GPUs: 256 against 16), an offset
  // only storage-aligned; elsewhere (lavapipe: 16 and 16) one word in.
  const uint64_t off = align > storage ? storage : 4;
  Tensor src = Tensor::zeros({64}), dst({64}), taps = Tensor::zeros({int64_t(1024 + align / 4)});
  std::array<uint32_t, 8> push{};  // XPush: 32 bytes
  const uint64_t before = device.stream().stats().dispatches;
  REQUIRE_THROWS_WITH(device.stream().dispatch(k, {src.span(), taps.span().sub(off, 4096), dst.span()}, push, {1, 1, 1}),
                      Contains("offset is not aligned"));
  CHECK(device.stream().stats().dispatches == before);
}

TEST_CASE("texel bindings need a format and buffer bindings must not have one") {
  Device& device = Device::global();
  Kernel& scale = device.kernels().get("runtime/scale_texel");
  Tensor src = Tensor::full({64}, 2.0f), dst({64});
  struct Push {
    uint32_t count;
    float scale;
  } push{16, 1.5f};
  REQUIRE_THROWS_WITH(device.stream().dispatch(scale, {src.span(), dst.span()}, push, {1, 1, 1}),
                      Contains("no texel format"));
  REQUIRE_THROWS_WITH(device.stream().dispatch(scale, {texel(src.span(), VK_FORMAT_R32G32B32A32_SFLOAT),
                                                       texel(dst.span(), VK_FORMAT_R32_SFLOAT)},
                                               push, {1, 1, 1}),
                      Contains("a texel format was given"));
  device.stream().dispatch(scale, {texel(src.span(), VK_FORMAT_R32G32B32A32_SFLOAT), dst.span()}, push, {1, 1, 1});
  for (float v : dst.to_vector<float>()) REQUIRE(v == 3.0f);
}

TEST_CASE("an unknown shader name is a clear error") {
  REQUIRE_THROWS_WITH(Device::global().kernels().get("runtime/nope"), Contains("no shader named 'runtime/nope'"));
}

TEST_CASE("specialization constants set the workgroup size and values, the cache keys on them") {
  Device& device = Device::global();
  Stream& stream = device.stream();
  size_t cached = device.kernels().size();
  Kernel& k32 = device.kernels().get("runtime/fill_index", {SpecConstant::u32(0, 32), SpecConstant::u32(1, 3),
                                                             SpecConstant::i32(2, -5)});
  Kernel& k128 = device.kernels().get("runtime/fill_index", {SpecConstant::u32(1, 3), SpecConstant::u32(0, 128),
                                                              SpecConstant::i32(2, -5)});
  Kernel& again = device.kernels().get("runtime/fill_index", {SpecConstant::i32(2, -5), SpecConstant::u32(0, 32),
                                                               SpecConstant::u32(1, 3)});
  CHECK(&again == &k32);  // same constants in another order: the same pipeline
  CHECK(&k32 != &k128);
  CHECK(device.kernels().size() >= cached + 2);
  CHECK(k32.local_size()[0] == 32);
  CHECK(k128.local_size()[0] == 128);
  const uint32_t n = 1000;
  Tensor a({n}, DType::I32), b({n}, DType::I32);
  stream.dispatch(k32, {a.span()}, n, stream.groups_for(k32, n));
  stream.dispatch(k128, {b.span()}, n, stream.groups_for(k128, n));
  auto va = a.to_vector<int32_t>(), vb = b.to_vector<int32_t>();
  for (uint32_t i = 0; i < n; ++i) {
    REQUIRE(va[i] == int32_t(3 * i) - 5);
    REQUIRE(vb[i] == va[i]);
  }
  REQUIRE_THROWS_WITH(device.kernels().get("runtime/fill_index", {SpecConstant::u32(9, 1)}),
                      Contains("no specialization constant with id 9"));
}
