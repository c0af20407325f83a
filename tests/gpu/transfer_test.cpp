// Upload/download round trips, bit-exact, on the mapped path and on the staging path.
#include <catch2/catch.hpp>

#include "heatnet/gpu/device.hpp"
#include "heatnet/gpu/stream.hpp"
#include "support/test_helpers.hpp"

using namespace heatnet;
using namespace heatnet::gpu;

static void round_trip(Device& device, size_t n) {
  auto data = test::pattern_bytes(n, static_cast<uint32_t>(n));
  Buffer buffer(device, n);
  device.stream().upload(BufferSpan(buffer), data.data());
  std::vector<std::byte> back(n, std::byte{0xAA});
  device.stream().download(BufferSpan(buffer), back.data());
  INFO("bytes: " << n);
  REQUIRE(test::first_mismatch(back, data) == -1);
}

static const size_t kSizes[] = {1, 3, 255, 256, 257, 4097, (1u << 20) + 13, (33u << 20) + 5,
                                (129u << 20) + 7};

TEST_CASE("upload and download round trips are bit-exact from 1 byte to above 128 MiB") {
  Device& device = Device::global();
  for (size_t n : kSizes) round_trip(device, n);
  device.stream().sync();
}

TEST_CASE("staging transfers round trip bit-exact when memory is not mapped") {
  DeviceOptions options = DeviceOptions::from_environment();
  options.force_staging = true;
  Device device(options);
  REQUIRE_FALSE(device.profile().unified_memory);
  Buffer probe(device, 16);
  REQUIRE(probe.mapped() == nullptr);
  for (size_t n : kSizes) round_trip(device, n);
  device.stream().sync();
}

TEST_CASE("a sub-range upload leaves the rest of the buffer alone") {
  Device& device = Device::global();
  Buffer buffer(device, 1024);
  std::vector<std::byte> zeros(1024, std::byte{0}), ones(100, std::byte{1});
  device.stream().upload(BufferSpan(buffer), zeros.data());
  device.stream().upload(BufferSpan(buffer, 500, 100), ones.data());
  std::vector<std::byte> back(1024);
  device.stream().download(BufferSpan(buffer), back.data());
  for (size_t i = 0; i < 1024; ++i) REQUIRE(back[i] == std::byte(i >= 500 && i < 600 ? 1 : 0));
}
