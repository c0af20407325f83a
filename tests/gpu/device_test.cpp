// Device choice (HEATNET_DEVICE by index or name), the profile, and validation messages
// turned into errors.
#include <catch2/catch.hpp>

#include "heatnet/error.hpp"
#include "heatnet/gpu/device.hpp"
#include "heatnet/gpu/stream.hpp"

using namespace heatnet;
using namespace heatnet::gpu;
using Catch::Matchers::Contains;

static const std::vector<DeviceCandidate> kMachine = {
    {0, "llvmpipe (LLVM 15.0.6, 256 bits)", VK_PHYSICAL_DEVICE_TYPE_CPU},
    {1, "Intel(R) UHD Graphics 770", VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU},
    {2, "NVIDIA GeForce RTX 4090", VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU},
    {3, "NVIDIA H100", VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU},
};

TEST_CASE("the default device is the first of the best type") {
  CHECK(choose_device(kMachine, "") == 2);
  std::vector<DeviceCandidate> no_discrete(kMachine.begin(), kMachine.begin() + 2);
  CHECK(choose_device(no_discrete, "") == 1);
  std::vector<DeviceCandidate> cpu_only(kMachine.begin(), kMachine.begin() + 1);
  CHECK(choose_device(cpu_only, "") == 0);
}

TEST_CASE("HEATNET_DEVICE picks by index or by case-insensitive name substring") {
  CHECK(choose_device(kMachine, "0") == 0);
  CHECK(choose_device(kMachine, "3") == 3);
  CHECK(choose_device(kMachine, "LLVMpipe") == 0);
  CHECK(choose_device(kMachine, "h100") == 3);
  CHECK(choose_device(kMachine, "nvidia") == 2);  // first match
  REQUIRE_THROWS_WITH(choose_device(kMachine, "7"), Contains("no device with that index") && Contains("3: NVIDIA H100"));
  REQUIRE_THROWS_AS(choose_device(kMachine, "radeon"), NoDeviceError);
  REQUIRE_THROWS_WITH(choose_device({}, ""), Contains("no Vulkan device"));
}

TEST_CASE("a real device opens by index and by name") {
  auto devices = enumerate_devices();
  REQUIRE_FALSE(devices.empty());
  DeviceOptions by_index = DeviceOptions::from_environment();
  by_index.selection = "0";
  Device a(by_index);
  CHECK(a.profile().name == devices[0].name);
  DeviceOptions by_name = by_index;
  by_name.selection = devices[0].name.substr(0, 4);
  Device b(by_name);
  CHECK(b.profile().name == devices[0].name);
  DeviceOptions missing = by_index;
  missing.selection = "no-such-device-anywhere";
  REQUIRE_THROWS_AS(Device(missing), NoDeviceError);
}

TEST_CASE("the profile holds the limits kernels need") {
  const DeviceProfile& p = Device::global().profile();
  CHECK(p.subgroup_size >= 1);
  CHECK(p.max_storage_range >= (1u << 27));
  CHECK(p.max_push_constants >= 128);
  CHECK(p.max_workgroup_invocations >= 128);
  CHECK(p.push_descriptors);
  CHECK_FALSE(p.name.empty());
}

TEST_CASE("validation messages become errors at the next sync") {
  DeviceOptions options = DeviceOptions::from_environment();
  if (!options.validation) {
    WARN("HEATNET_VALIDATE is off: nothing to check");
    return;
  }
  Device device(options);
  // A zero-sized buffer is invalid usage (VUID-VkBufferCreateInfo-size-00912).
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = 0;
  info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  VkBuffer buffer = VK_NULL_HANDLE;
  vkCreateBuffer(device.handle(), &info, nullptr, &buffer);
  if (buffer) vkDestroyBuffer(device.handle(), buffer, nullptr);
  REQUIRE(device.validation_message_count() > 0);
  REQUIRE_THROWS_AS(device.stream().sync(), ValidationError);
  device.stream().sync();  // reported once, then clear
}
