#pragma once
// Block suballocator: few large VkDeviceMemory blocks, each with one VkBuffer, carved into
// size classes (four per power of two) that are recycled through per-class free lists.
// Small classes come from 64 MiB arenas; large ones get a dedicated block that is kept for
// reuse until trim(). GPU ordering of reused memory is the Stream's hazard tracking; host
// access waits on the allocation's last-use serial, which travels with the memory.
#include <vulkan/vulkan_core.h>

#include <cstdint>
#include <mutex>
#include <vector>

#include "heatnet/gpu/buffer.hpp"

namespace heatnet::gpu {

struct AllocatorStats {
  uint64_t reserved_bytes = 0;   // VkDeviceMemory held, all kinds
  uint64_t in_use_bytes = 0;     // size-class bytes handed out
  uint64_t blocks = 0;
  uint64_t allocations = 0;      // total allocate() calls
  uint64_t reused = 0;           // of which served from a free list
};

class Allocator {
 public:
  static constexpr uint64_t kArenaBytes = 64ull << 20;
  static constexpr uint64_t kLargestArenaClass = 4ull << 20;
  static constexpr uint64_t kAlignment = 256;

  explicit Allocator(Device& device);
  ~Allocator();
  Allocator(const Allocator&) = delete;
  Allocator& operator=(const Allocator&) = delete;

  Allocation allocate(uint64_t bytes, MemoryKind kind);
  void release(const Allocation& allocation);
  // Frees cached dedicated blocks (waits for the device first).
  void trim();
  AllocatorStats stats() const;

  // The size class a request falls in: 256 B steps up to 1 KiB, then 4 per power of two.
  static uint32_t size_class(uint64_t bytes);
  static uint64_t class_bytes(uint32_t size_class);

 private:
  struct Block {
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceSize size = 0;
    VkDeviceSize used = 0;  // bump pointer for arenas
    std::byte* mapped = nullptr;
    MemoryKind kind = MemoryKind::Device;
    bool dedicated = false;
  };
  uint32_t create_block(VkDeviceSize size, MemoryKind kind, bool dedicated);
  uint32_t memory_type(uint32_t type_bits, MemoryKind kind) const;
  void destroy_block(Block& block);

  Device& device_;
  mutable std::mutex mutex_;
  std::vector<Block> blocks_;
  // free_[kind][class]: allocations ready for reuse
  std::vector<std::vector<Allocation>> free_[2];
  uint32_t current_arena_[2] = {UINT32_MAX, UINT32_MAX};
  AllocatorStats stats_;
  VkMemoryPropertyFlags device_flags_ = 0;
};

}  // namespace heatnet::gpu
