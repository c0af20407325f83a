// heatnet devices [--json]: every Vulkan device with the limits and features kernels use.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "heatnet/gpu/device.hpp"

namespace heatnet::cli {

static std::string api_string(uint32_t v) {
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
         std::to_string(VK_API_VERSION_PATCH(v));
}

static nlohmann::json to_json(const gpu::DeviceProfile& d, uint32_t index) {
  return {
      {"index", index},
      {"name", d.name},
      {"type", d.type},
      {"driver", d.driver},
      {"vulkan", api_string(d.api_version)},
      {"vendor_id", d.vendor_id},
      {"device_id", d.device_id},
      {"memory_bytes", d.device_memory_bytes},
      {"unified_memory", d.unified_memory},
      {"subgroup_size", d.subgroup_size},
      {"shared_memory_bytes", d.max_shared_memory},
      {"max_workgroup_invocations", d.max_workgroup_invocations},
      {"max_storage_range_bytes", d.max_storage_range},
      {"max_texel_elements", d.max_texel_elements},
      {"max_push_constant_bytes", d.max_push_constants},
      {"timestamps", d.timestamp_period_ns > 0},
      {"features",
       {{"push_descriptors", d.push_descriptors},
        {"float_atomic_add", d.float_atomic_add},
        {"fp16_arithmetic", d.fp16_arithmetic},
        {"storage_16bit", d.storage_16bit},
        {"int64", d.int64},
        {"cooperative_matrix", d.cooperative_matrix},
        {"buffer_device_address", d.buffer_device_address}}},
  };
}

void add_devices_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("devices", "List every Vulkan device with the limits and features heatnet uses");
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "Print JSON instead of a table");
  cmd->callback([json] {
    auto devices = gpu::enumerate_devices();
    if (*json) {
      nlohmann::json out = nlohmann::json::array();
      for (uint32_t i = 0; i < devices.size(); ++i) out.push_back(to_json(devices[i], i));
      std::cout << out.dump(2) << "\n";
      return;
    }
    if (devices.empty()) std::printf("no Vulkan devices\n");
    auto yes = [](bool b) { return b ? "yes" : "no"; };
    for (uint32_t i = 0; i < devices.size(); ++i) {
      const auto& d = devices[i];
      std::printf("%u: %s (%s)\n", i, d.name.c_str(), d.type.c_str());
      std::printf("   driver            %s, Vulkan %s\n", d.driver.c_str(), api_string(d.api_version).c_str());
      std::printf("   memory            %.1f GiB%s\n", d.device_memory_bytes / double(1ull << 30),
                  d.unified_memory ? ", unified (mapped, no staging)" : ", staged transfers");
      std::printf("   subgroup          %u lanes\n", d.subgroup_size);
      std::printf("   shared memory     %u KiB, %u invocations per group\n", d.max_shared_memory / 1024,
                  d.max_workgroup_invocations);
      std::printf("   storage range     %llu MiB per binding, %llu texels per texel buffer\n",
                  (unsigned long long)(d.max_storage_range >> 20), (unsigned long long)d.max_texel_elements);
      std::printf("   push constants    %u bytes\n", d.max_push_constants);
      std::printf("   features          push descriptors %s, float atomic add %s, fp16 %s, 16-bit storage %s,\n"
                  "                     cooperative matrix %s, buffer device address %s, timestamps %s\n",
                  yes(d.push_descriptors), yes(d.float_atomic_add), yes(d.fp16_arithmetic), yes(d.storage_16bit),
                  yes(d.cooperative_matrix), yes(d.buffer_device_address), yes(d.timestamp_period_ns > 0));
    }
  });
}

}  // namespace heatnet::cli
