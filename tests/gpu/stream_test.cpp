// Dispatch recording: dependent chains, barriers only on hazards, chunked submits, and
// host access that waits for exactly the work it depends on.
#include <catch2/catch.hpp>

#include "heatnet/gpu/device.hpp"
#include "heatnet/gpu/kernel.hpp"
#include "heatnet/gpu/stream.hpp"
#include "heatnet/tensor/tensor.hpp"

using namespace heatnet;
using namespace heatnet::gpu;

namespace {
struct PushAdd {
  uint32_t count, value;
};
}  // namespace

TEST_CASE("1000 dependent dispatches in one command buffer give the exact result") {
  Device& device = Device::global();
  Stream& stream = device.stream();
  Kernel& add = device.kernels().get("runtime/add_scalar");
  const uint32_t n = 1000;
  Tensor data = Tensor::zeros({333}, DType::I32);
  stream.sync();
  stream.set_submit_every(4096);
  StreamStats before = stream.stats();
  for (uint32_t i = 0; i < n; ++i) stream.dispatch(add, {data.span()}, PushAdd{333, i + 1}, stream.groups_for(add, 333));
  stream.sync();
  StreamStats after = stream.stats();
  stream.set_submit_every(1024);
  CHECK(after.dispatches - before.dispatches == n);
  CHECK(after.submits - before.submits == 1);
  CHECK(after.barriers - before.barriers == n - 1);  // each dispatch reads what the last wrote
  auto values = data.to_vector<int32_t>();
  for (int32_t v : values) REQUIRE(v == int32_t(n * (n + 1) / 2));
}

TEST_CASE("dispatches on disjoint ranges need no barrier, overlapping ones do") {
  Device& device = Device::global();
  Stream& stream = device.stream();
  Kernel& add = device.kernels().get("runtime/add_scalar");
  Tensor data = Tensor::zeros({256}, DType::I32);
  stream.sync();
  StreamStats before = stream.stats();
  // Four disjoint quarters of one buffer: independent.
  for (int q = 0; q < 4; ++q)
    stream.dispatch(add, {data.span().sub(q * 256, 256)}, PushAdd{64, uint32_t(q + 1)}, {1, 1, 1});
  CHECK(stream.stats().barriers == before.barriers);
  // The whole buffer overlaps all four: one barrier.
  stream.dispatch(add, {data.span()}, PushAdd{256, 10}, {4, 1, 1});
  CHECK(stream.stats().barriers == before.barriers + 1);
  stream.sync();
  auto values = data.to_vector<int32_t>();
  for (int i = 0; i < 256; ++i) REQUIRE(values[i] == i / 64 + 1 + 10);
}

TEST_CASE("chunked submits keep a long chain exact") {
  Device& device = Device::global();
  Stream& stream = device.stream();
  Kernel& add = device.kernels().get("runtime/add_scalar");
  Tensor data = Tensor::zeros({64}, DType::I32);
  stream.sync();
  stream.set_submit_every(7);
  StreamStats before = stream.stats();
  for (int i = 0; i < 100; ++i) stream.dispatch(add, {data.span()}, PushAdd{64, 1}, {1, 1, 1});
  stream.sync();
  stream.set_submit_every(1024);
  CHECK(stream.stats().submits - before.submits == 15);  // 14 full chunks of 7 + the rest
  for (int32_t v : data.to_vector<int32_t>()) REQUIRE(v == 100);
}

TEST_CASE("reading a result waits for the dispatch that wrote it, without an explicit sync") {
  Device& device = Device::global();
  Stream& stream = device.stream();
  Kernel& add = device.kernels().get("runtime/add_scalar");
  Tensor data = Tensor::zeros({4096}, DType::I32);
  for (int i = 0; i < 20; ++i) stream.dispatch(add, {data.span()}, PushAdd{4096, 2}, stream.groups_for(add, 4096));
  for (int32_t v : data.to_vector<int32_t>()) REQUIRE(v == 40);
}

TEST_CASE("memory freed while GPU work is pending is reused safely") {
  Device& device = Device::global();
  Stream& stream = device.stream();
  Kernel& add = device.kernels().get("runtime/add_scalar");
  std::vector<int32_t> expect;
  for (int round = 0; round < 5; ++round) {
    Tensor a = Tensor::from<int32_t>({1000}, std::vector<int32_t>(1000, round));
    stream.dispatch(add, {a.span()}, PushAdd{1000, 7}, stream.groups_for(add, 1000));
    Tensor b = a.clone();  // recorded, not yet run
    a = Tensor();          // a's memory goes back to the allocator while the GPU still needs it
    Tensor c = Tensor::from<int32_t>({1000}, std::vector<int32_t>(1000, -1));  // may reuse it
    for (int32_t v : b.to_vector<int32_t>()) REQUIRE(v == round + 7);
    for (int32_t v : c.to_vector<int32_t>()) REQUIRE(v == -1);
  }
}

TEST_CASE("work folded into two group dimensions covers every element once") {
  Device& device = Device::global();
  Stream& stream = device.stream();
  Kernel& fill = device.kernels().get("runtime/fill_index", {SpecConstant::u32(0, 1)});
  const uint32_t count = 70000;  // > 65535 groups of one invocation: folds into y
  Groups g = stream.groups_for(fill, count);
  CHECK(g.y > 1);
  Tensor out({count}, DType::I32);
  stream.dispatch(fill, {out.span()}, count, g);
  auto v = out.to_vector<int32_t>();
  for (uint32_t i = 0; i < count; ++i) REQUIRE(v[i] == int32_t(i));
}

TEST_CASE("HEATNET_PROFILE timestamps every dispatch by kernel name") {
  DeviceOptions options = DeviceOptions::from_environment();
  options.profile = true;
  Device device(options);
  if (device.profile().timestamp_period_ns <= 0) {
    WARN("device has no timestamps");
    return;
  }
  Kernel& add = device.kernels().get("runtime/add_scalar");
  Buffer buffer(device, 256);
  device.stream().fill(BufferSpan(buffer), 0);
  for (int i = 0; i < 10; ++i) device.stream().dispatch(add, {BufferSpan(buffer)}, PushAdd{64, 1}, {1, 1, 1});
  device.stream().sync();
  const auto& t = device.stream().timings();
  REQUIRE(t.count("runtime/add_scalar") == 1);
  CHECK(t.at("runtime/add_scalar").count == 10);
  CHECK(t.at("runtime/add_scalar").total_ms > 0);
}
