// Tensors above maxStorageBufferRange: kernels split them into ranges the device can bind;
// a single binding over the limit is refused with a clear error.
#include <catch2/catch.hpp>

#include "heatnet/error.hpp"
#include "heatnet/gpu/device.hpp"
#include "heatnet/gpu/kernel.hpp"
#include "heatnet/gpu/stream.hpp"
#include "heatnet/tensor/tensor.hpp"
#include "support/test_helpers.hpp"

using namespace heatnet;
using namespace heatnet::gpu;
using Catch::Matchers::Contains;

TEST_CASE("a shader copy of a tensor larger than the storage range works in chunks") {
  Device& device = Device::global();
  Stream& stream = device.stream();
  const uint64_t limit = device.profile().max_storage_range;
  const uint64_t bytes = std::min<uint64_t>(limit, 1ull << 30) + (8u << 20);  // above the limit
  auto data = test::pattern_bytes(bytes, 7);
  Tensor src({static_cast<int64_t>(bytes / 4)}, DType::I32), dst({static_cast<int64_t>(bytes / 4)}, DType::I32);
  src.upload(data.data());
  Kernel& copy = device.kernels().get("runtime/copy_words");
  REQUIRE_THROWS_WITH(stream.dispatch(copy, {src.span(), dst.span()}, uint32_t(bytes / 16), {1, 1, 1}),
                      Contains("exceeds the device's") && Contains("split"));
  const uint64_t chunk = 64ull << 20;
  for (uint64_t off = 0; off < bytes; off += chunk) {
    uint64_t n = std::min(chunk, bytes - off);
    uint32_t count = static_cast<uint32_t>(n / 16);
    stream.dispatch(copy, {src.span().sub(off, n), dst.span().sub(off, n)}, count, stream.groups_for(copy, count));
  }
  std::vector<std::byte> back(bytes);
  dst.download(back.data());
  REQUIRE(test::first_mismatch(back, data) == -1);
}
