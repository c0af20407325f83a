// heatnet bench runtime: what the runtime itself costs. Per-dispatch overhead of the Stream
// beside a bare Vulkan loop doing the same dispatches; submit round trip; upload/download and
// a shader copy beside memcpy.
#include "bench_runtime.hpp"
#include "bench_timing.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <nlohmann/json.hpp>
#include <vector>

#include "heatnet/error.hpp"
#include "heatnet/gpu/device.hpp"
#include "heatnet/gpu/kernel.hpp"
#include "heatnet/gpu/stream.hpp"
#include "heatnet/io/atomic_file.hpp"
#include "heatnet/tensor/tensor.hpp"

namespace heatnet::cli {
namespace {

// Best wall time of `repeats` runs after a warm-up.
double best_of(int repeats, const std::function<void()>& fn) { return best_seconds(repeats, fn).wall; }

void check(VkResult r, const char* what) {
  if (r < 0) throw heatnet::VulkanError(std::string("bench: ") + what + " failed");
}

struct PushAdd {
  uint32_t count, value;
};

// A command pool, one primary command buffer and a fence, outside heatnet's Stream.
struct RawCommands {
  VkDevice device;
  VkCommandPool pool = VK_NULL_HANDLE;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  VkFence fence = VK_NULL_HANDLE;
  explicit RawCommands(gpu::Device& dev) : device(dev.handle()) {
    VkCommandPoolCreateInfo pi{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pi.queueFamilyIndex = dev.queue_family();
    check(vkCreateCommandPool(device, &pi, nullptr, &pool), "vkCreateCommandPool");
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = pool;
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    check(vkAllocateCommandBuffers(device, &ai, &cmd), "vkAllocateCommandBuffers");
    VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    check(vkCreateFence(device, &fi, nullptr, &fence), "vkCreateFence");
  }
  ~RawCommands() {
    if (fence) vkDestroyFence(device, fence, nullptr);
    if (pool) vkDestroyCommandPool(device, pool, nullptr);
  }
  RawCommands(const RawCommands&) = delete;
  RawCommands& operator=(const RawCommands&) = delete;
};

// N dependent dispatches of runtime/add_scalar in one command buffer, recorded with raw
// Vulkan calls: the floor the Stream is measured against.
double bare_dispatch_seconds(gpu::Device& dev, gpu::Kernel& k, gpu::Buffer& buf, int n) {
  RawCommands raw(dev);
  VkDevice d = raw.device;
  VkCommandPool pool = raw.pool;
  VkCommandBuffer cmd = raw.cmd;
  VkFence fence = raw.fence;
  double seconds = best_of(3, [&] {
    check(vkResetCommandPool(d, pool, 0), "vkResetCommandPool");
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    vkBeginCommandBuffer(cmd, &bi);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, k.pipeline());
    VkDescriptorBufferInfo info{buf.handle(), buf.offset(), 256};
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.descriptorCount = 1;
    w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    w.pBufferInfo = &info;
    PushAdd push{64, 1};
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER, nullptr, VK_ACCESS_SHADER_WRITE_BIT,
                       VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT};
    for (int i = 0; i < n; ++i) {
      dev.push_descriptor_fn()(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, k.layout(), 0, 1, &w);
      vkCmdPushConstants(cmd, k.layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
      vkCmdDispatch(cmd, 1, 1, 1);
      vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1,
                           &mb, 0, nullptr, 0, nullptr);
    }
    vkEndCommandBuffer(cmd);
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd;
    check(vkQueueSubmit(dev.queue(), 1, &si, fence), "vkQueueSubmit");
    check(vkWaitForFences(d, 1, &fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
    vkResetFences(d, 1, &fence);
  });
  return seconds;
}

double submit_round_trip_seconds(gpu::Device& dev, int n) {
  RawCommands raw(dev);
  VkDevice d = raw.device;
  VkCommandBuffer cmd = raw.cmd;
  VkFence fence = raw.fence;
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  vkBeginCommandBuffer(cmd, &bi);
  vkEndCommandBuffer(cmd);
  double seconds = best_of(3, [&] {
    for (int i = 0; i < n; ++i) {
      VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
      si.commandBufferCount = 1;
      si.pCommandBuffers = &cmd;
      check(vkQueueSubmit(dev.queue(), 1, &si, fence), "vkQueueSubmit");
      check(vkWaitForFences(d, 1, &fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
      vkResetFences(d, 1, &fence);
    }
  });
  return seconds / n;
}

}  // namespace

void add_bench_runtime(CLI::App& bench) {
  auto* cmd = bench.add_subcommand("runtime", "Dispatch overhead, submit round trip, transfer and copy bandwidth");
  auto json_path = std::make_shared<std::string>();
  auto dispatches = std::make_shared<int>(2000);
  auto mib = std::make_shared<int>(256);
  cmd->add_option("--json", *json_path, "Also write the results to this JSON file");
  cmd->add_option("--dispatches", *dispatches, "Dispatches per timing")->check(CLI::Range(10, 1000000));
  cmd->add_option("--mib", *mib, "Transfer and copy size in MiB")->check(CLI::Range(1, 8192));
  cmd->callback([=] {
    gpu::Device& dev = gpu::Device::global();
    gpu::Stream& stream = dev.stream();
    const int n = *dispatches;
    std::printf("device: %s (%s)\n", dev.profile().name.c_str(), dev.profile().driver.c_str());

    gpu::Kernel& add = dev.kernels().get("runtime/add_scalar");
    Tensor counter = Tensor::zeros({64}, DType::I32);
    stream.sync();
    double bare = bare_dispatch_seconds(dev, add, *counter.storage(), n) / n;
    stream.set_submit_every(1024);
    double ours = best_of(3, [&] {
      for (int i = 0; i < n; ++i) stream.dispatch(add, {counter.span()}, PushAdd{64, 1}, {1, 1, 1});
      stream.sync();
    }) / n;
    double independent = 0;
    {
      std::vector<Tensor> counters;
      for (int i = 0; i < 16; ++i) counters.push_back(Tensor::zeros({64}, DType::I32));
      independent = best_of(3, [&] {
        for (int i = 0; i < n; ++i)
          stream.dispatch(add, {counters[static_cast<size_t>(i % 16)].span()}, PushAdd{64, 1}, {1, 1, 1});
        stream.sync();
      }) / n;
    }
    double round_trip = submit_round_trip_seconds(dev, 200);

    const uint64_t bytes = uint64_t(*mib) << 20;
    std::vector<std::byte> host(bytes), back(bytes);
    for (uint64_t i = 0; i < bytes; i += 4096) host[i] = std::byte(i >> 12), back[i] = std::byte(0);
    double memcpy_s = best_of(3, [&] { std::memcpy(back.data(), host.data(), bytes); });
    Tensor t({static_cast<int64_t>(bytes / 4)}, DType::I32), u({static_cast<int64_t>(bytes / 4)}, DType::I32);
    t.upload(host.data());  // first touch of fresh pages is not what we measure
    u.upload(host.data());
    stream.sync();
    double upload_s = best_of(3, [&] { t.upload(host.data()); stream.sync(); });
    double download_s = best_of(3, [&] { t.download(back.data()); });

    gpu::Kernel& copy = dev.kernels().get("runtime/copy_words");
    const uint64_t chunk = std::min<uint64_t>(dev.profile().max_storage_range, 64ull << 20) / 16 * 16;
    auto shader_copy = [&] {
      for (uint64_t off = 0; off < bytes; off += chunk) {
        uint64_t nbytes = std::min(chunk, bytes - off);
        uint32_t count = static_cast<uint32_t>(nbytes / 16);
        stream.dispatch(copy, {t.span().sub(off, nbytes), u.span().sub(off, nbytes)}, count,
                        stream.groups_for(copy, count));
      }
      stream.sync();
    };
    double copy_s = best_of(3, shader_copy);

    auto gbs = [&](double s) { return double(bytes) / s / 1e9; };
    std::printf("dispatch, bare Vulkan loop      %8.2f us  (push descriptor + push constants + dispatch + barrier)\n", bare * 1e6);
    std::printf("dispatch, heatnet Stream        %8.2f us  (%.2fx the bare loop; dependent chain)\n", ours * 1e6, ours / bare);
    std::printf("dispatch, independent           %8.2f us  (%.2fx; no barriers needed)\n", independent * 1e6, independent / bare);
    std::printf("submit + wait round trip        %8.2f us\n", round_trip * 1e6);
    std::printf("memcpy (host peak)              %8.2f GB/s  (%d MiB)\n", gbs(memcpy_s), *mib);
    std::printf("upload                          %8.2f GB/s  (%.2fx memcpy%s)\n", gbs(upload_s), memcpy_s / upload_s,
                dev.profile().unified_memory ? ", mapped" : ", staged");
    std::printf("download                        %8.2f GB/s  (%.2fx memcpy)\n", gbs(download_s), memcpy_s / download_s);
    std::printf("shader copy                     %8.2f GB/s  (%.2fx memcpy; bytes copied per second)\n", gbs(copy_s),
                memcpy_s / copy_s);
    if (!json_path->empty()) {
      nlohmann::json j = {
          {"device", dev.profile().name},
          {"driver", dev.profile().driver},
          {"dispatches", n},
          {"bare_dispatch_us", bare * 1e6},
          {"stream_dispatch_us", ours * 1e6},
          {"stream_independent_dispatch_us", independent * 1e6},
          {"stream_over_bare", ours / bare},
          {"submit_round_trip_us", round_trip * 1e6},
          {"transfer_bytes", bytes},
          {"memcpy_gbs", gbs(memcpy_s)},
          {"upload_gbs", gbs(upload_s)},
          {"download_gbs", gbs(download_s)},
          {"shader_copy_gbs", gbs(copy_s)},
          {"unified_memory", dev.profile().unified_memory},
      };
      io::write_atomic(*json_path, j.dump(2) + "\n");
    }
  });
}

}  // namespace heatnet::cli
