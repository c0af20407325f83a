#pragma once
// A Buffer is one suballocation of device memory, returned to its allocator's free list when
// the last owner lets go. Tensors hold Buffers through shared_ptr; kernels bind BufferSpans.
#include <vulkan/vulkan_core.h>

#include <cstddef>
#include <cstdint>
#include <memory>

namespace heatnet::gpu {

class Device;

enum class MemoryKind : uint8_t {
  Device,   // where kernels run; host-mapped when the device has unified memory
  Staging,  // host-visible memory for uploads and downloads through a copy
};

// Where an allocation lives inside the allocator's blocks.
struct Allocation {
  VkBuffer buffer = VK_NULL_HANDLE;  // the block's VkBuffer (shared by its suballocations)
  VkDeviceSize offset = 0;           // into that VkBuffer
  VkDeviceSize size = 0;             // the size-class size (>= the requested size)
  std::byte* mapped = nullptr;       // host pointer when the memory is mapped, else null
  uint32_t block = 0;
  uint32_t size_class = 0;
  MemoryKind kind = MemoryKind::Device;
  uint64_t last_use = 0;  // timeline serial of the last GPU work that touched this memory
};

class Buffer {
 public:
  Buffer(Device& device, size_t bytes, MemoryKind kind = MemoryKind::Device);
  ~Buffer();
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  static std::shared_ptr<Buffer> make(size_t bytes, MemoryKind kind = MemoryKind::Device);

  Device& device() const { return *device_; }
  size_t size() const { return bytes_; }  // the size asked for
  VkBuffer handle() const { return alloc_.buffer; }
  VkDeviceSize offset() const { return alloc_.offset; }
  std::byte* mapped() const { return alloc_.mapped; }
  MemoryKind kind() const { return alloc_.kind; }

  // Set by the Stream whenever recorded work touches the buffer; host access waits for it.
  uint64_t last_use() const { return alloc_.last_use; }
  void mark_used(uint64_t serial) { alloc_.last_use = serial; }

 private:
  Device* device_;
  size_t bytes_;
  Allocation alloc_;
};

// A byte range of a Buffer: what a kernel binding or a copy sees.
struct BufferSpan {
  Buffer* buffer = nullptr;
  uint64_t offset = 0;  // bytes from the buffer's start
  uint64_t bytes = 0;

  BufferSpan() = default;
  BufferSpan(Buffer& b) : buffer(&b), offset(0), bytes(b.size()) {}
  BufferSpan(Buffer& b, uint64_t off, uint64_t n) : buffer(&b), offset(off), bytes(n) {}
  BufferSpan sub(uint64_t off, uint64_t n) const { return {*buffer, offset + off, n}; }
};

}  // namespace heatnet::gpu
