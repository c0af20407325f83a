// The block suballocator: size classes, reuse without growth, and GPU-safe reuse.
#include <catch2/catch.hpp>

#include <algorithm>
#include <memory>
#include <random>

#include "heatnet/gpu/allocator.hpp"
#include "heatnet/gpu/device.hpp"

using namespace heatnet::gpu;

TEST_CASE("size classes cover every request with at most 25% slack") {
  for (uint64_t n : {1ull, 255ull, 256ull, 257ull, 1000ull, 1024ull, 1025ull, 4095ull, 65537ull,
                     (5ull << 20) + 1, (1ull << 30) + 3}) {
    uint64_t c = Allocator::class_bytes(Allocator::size_class(n));
    INFO("request " << n << " -> class of " << c);
    REQUIRE(c >= n);
    REQUIRE(c % 256 == 0);
    REQUIRE(c <= std::max<uint64_t>(256, n + n / 4 + 256));
  }
  for (uint32_t c = 0; c < 100; ++c) {
    REQUIRE(Allocator::class_bytes(c + 1) > Allocator::class_bytes(c));
    REQUIRE(Allocator::size_class(Allocator::class_bytes(c)) == c);
  }
}

TEST_CASE("10,000 allocate/free cycles of mixed sizes reuse memory without growth") {
  Device& device = Device::global();
  Allocator& allocator = device.allocator();
  const uint64_t sizes[] = {4, 100, 256, 1000, 4096, 65536, 300000, 1u << 20, 3u << 20, 5u << 20, 9u << 20, 17u << 20};
  std::mt19937 rng(42);
  auto cycle = [&] {
    std::vector<std::unique_ptr<Buffer>> live;
    std::vector<uint64_t> order(std::begin(sizes), std::end(sizes));
    std::shuffle(order.begin(), order.end(), rng);
    size_t keep = 1 + rng() % order.size();  // a random subset, allocated in random order
    for (size_t i = 0; i < keep; ++i) live.push_back(std::make_unique<Buffer>(device, order[i] - rng() % 4));
    std::shuffle(live.begin(), live.end(), rng);
    live.clear();
  };
  for (int i = 0; i < 50; ++i) cycle();
  AllocatorStats warm = allocator.stats();
  for (int i = 0; i < 10000; ++i) cycle();
  AllocatorStats after = allocator.stats();
  CHECK(after.reserved_bytes == warm.reserved_bytes);
  CHECK(after.blocks == warm.blocks);
  CHECK(after.in_use_bytes == warm.in_use_bytes);
  CHECK(after.reused - warm.reused == after.allocations - warm.allocations);  // every one reused
}

TEST_CASE("trim releases cached dedicated blocks") {
  Device& device = Device::global();
  { Buffer big(device, 40u << 20); }
  uint64_t before = device.allocator().stats().reserved_bytes;
  device.allocator().trim();
  CHECK(device.allocator().stats().reserved_bytes < before);
  Buffer again(device, 40u << 20);  // still allocatable afterwards
  CHECK(again.size() == (40u << 20));
}
