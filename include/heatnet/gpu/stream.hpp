#pragma once
// The Stream records work for the device's one compute queue. Dispatches go into a command
// buffer with push descriptors; a barrier is inserted only when a dispatch or copy touches a
// byte range written (or, for writes, read) since the last barrier. Command buffers are
// submitted in chunks so the device starts early; sync() waits for everything recorded.
// Host access (upload/download) waits only for the work that last touched that memory.
#include <vulkan/vulkan_core.h>

#include <cstdint>
#include <initializer_list>
#include <map>
#include <span>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "heatnet/gpu/buffer.hpp"

namespace heatnet::gpu {

class Device;
class Kernel;

// One descriptor binding: a buffer range, plus a texel format for texel-buffer bindings.
struct Arg {
  BufferSpan span;
  VkFormat texel_format = VK_FORMAT_UNDEFINED;
  Arg(const BufferSpan& s) : span(s) {}
  Arg(Buffer& b) : span(b) {}
  Arg(const BufferSpan& s, VkFormat f) : span(s), texel_format(f) {}
};
inline Arg texel(const BufferSpan& s, VkFormat format) { return {s, format}; }

struct Groups {
  uint32_t x = 1, y = 1, z = 1;
};

struct StreamStats {
  uint64_t dispatches = 0;
  uint64_t copies = 0;
  uint64_t barriers = 0;
  uint64_t submits = 0;
  uint64_t syncs = 0;
};

// Per-kernel GPU time from HEATNET_PROFILE=1 timestamps.
struct KernelTiming {
  uint64_t count = 0;
  double total_ms = 0;
};

class Stream {
 public:
  explicit Stream(Device& device);
  ~Stream();
  Stream(const Stream&) = delete;
  Stream& operator=(const Stream&) = delete;

  // Records one dispatch. `args` must match the kernel's bindings in number and kind and
  // `push` its push-constant block in size, else KernelMismatchError before anything records.
  template <class Push>
  void dispatch(const Kernel& k, std::initializer_list<Arg> args, const Push& push, Groups groups) {
    static_assert(std::is_trivially_copyable_v<Push>, "push constants must be trivially copyable");
    static_assert(sizeof(Push) <= 128, "push constants are limited to 128 bytes");
    dispatch_raw(k, std::span(args.begin(), args.size()), &push, sizeof(Push), groups);
  }
  void dispatch(const Kernel& k, std::initializer_list<Arg> args, Groups groups) {
    dispatch_raw(k, std::span(args.begin(), args.size()), nullptr, 0, groups);
  }
  void dispatch_raw(const Kernel& k, std::span<const Arg> args, const void* push, uint32_t push_bytes,
                    Groups groups);
  // Groups to cover `count` invocations along x with the kernel's workgroup size, folding
  // into y when x would exceed the device's group-count limit (kernels use hn_global_index()).
  Groups groups_for(const Kernel& k, uint64_t count) const;

  void copy(const BufferSpan& src, const BufferSpan& dst);
  void fill(const BufferSpan& dst, uint32_t word);  // bytes must be a multiple of 4

  // Host transfers. Mapped memory is copied directly after the last GPU use completes;
  // otherwise through staging buffers and a transfer on the queue.
  void upload(const BufferSpan& dst, const void* src);
  void download(const BufferSpan& src, void* dst);

  void flush();  // submit what is recorded, do not wait
  void sync();   // submit and wait for all recorded work; reports validation messages
  void wait_for(uint64_t serial);  // host waits until `serial` has completed (flushing if needed)

  // The serial the work being recorded now will signal.
  uint64_t recording_serial() const { return submitted_ + 1; }
  void set_submit_every(uint32_t dispatches) { submit_every_ = dispatches ? dispatches : 1; }
  const StreamStats& stats() const { return stats_; }
  const std::map<std::string, KernelTiming>& timings() const { return timings_; }
  void clear_texel_views();

 private:
  struct Range {
    VkBuffer buffer;
    uint64_t begin, end;
  };
  struct Batch {
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    uint64_t serial = 0;
    VkQueryPool queries = VK_NULL_HANDLE;
    std::vector<std::string> query_names;  // kernel name per timestamp pair
  };
  void begin_if_needed();
  void touch(const BufferSpan& span, bool reads, bool writes);
  // Whether touching `span` (writing it if `writes`) needs a barrier first.
  bool conflicts(const BufferSpan& span, bool writes) const;
  void barrier();
  void collect_timings(Batch& b);
  void recycle(uint64_t done);  // finished command buffers back to the spare list
  VkBufferView texel_view(const BufferSpan& span, VkFormat format);

  Device& device_;
  VkCommandPool pool_ = VK_NULL_HANDLE;
  std::vector<Batch> in_flight_;
  std::vector<Batch> spare_;
  Batch current_;
  bool recording_ = false;
  uint64_t submitted_ = 0;
  uint32_t submit_every_ = 1024;
  uint32_t in_batch_ = 0;
  VkPipeline bound_ = VK_NULL_HANDLE;
  std::vector<Range> reads_, writes_;
  StreamStats stats_;
  std::map<std::string, KernelTiming> timings_;
  std::map<std::tuple<VkBuffer, uint64_t, uint64_t, VkFormat>, VkBufferView> views_;
  uint32_t max_queries_ = 0;
};

}  // namespace heatnet::gpu
