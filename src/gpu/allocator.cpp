#include "heatnet/gpu/allocator.hpp"

#include <algorithm>
#include <bit>
#include <string>

#include "gpu/vk_check.hpp"
#include "heatnet/error.hpp"
#include "heatnet/gpu/device.hpp"
#include "heatnet/gpu/stream.hpp"

namespace heatnet::gpu {

uint32_t Allocator::size_class(uint64_t bytes) {
  if (bytes <= 1024) return bytes == 0 ? 0 : static_cast<uint32_t>((bytes - 1) / 256);
  uint32_t k = 63 - static_cast<uint32_t>(std::countl_zero(bytes - 1));  // 2^k < bytes <= 2^(k+1)
  uint64_t base = 1ull << k, step = base / 4;
  uint64_t j = (bytes - base + step - 1) / step;  // 1..4
  return 4 + (k - 10) * 4 + static_cast<uint32_t>(j - 1);
}

uint64_t Allocator::class_bytes(uint32_t c) {
  if (c < 4) return (c + 1) * 256ull;
  uint32_t k = 10 + (c - 4) / 4, j = (c - 4) % 4 + 1;
  return (1ull << k) + j * ((1ull << k) / 4);
}

Allocator::Allocator(Device& device) : device_(device) {}

Allocator::~Allocator() {
  for (auto& b : blocks_) destroy_block(b);
}

void Allocator::destroy_block(Block& b) {
  VkDevice dev = device_.handle();
  if (b.buffer) vkDestroyBuffer(dev, b.buffer, nullptr);
  if (b.memory) vkFreeMemory(dev, b.memory, nullptr);  // unmaps implicitly
  if (b.memory) stats_.reserved_bytes -= b.size, --stats_.blocks;
  b = Block{};
}

uint32_t Allocator::memory_type(uint32_t type_bits, MemoryKind kind) const {
  VkPhysicalDeviceMemoryProperties props;
  vkGetPhysicalDeviceMemoryProperties(device_.physical(), &props);
  const auto& profile = device_.profile();
  constexpr auto local = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
  constexpr auto host = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  // Candidates in order of preference: the first whose flags are all present wins.
  std::vector<VkMemoryPropertyFlags> wanted;
  if (kind == MemoryKind::Device) {
    if (profile.unified_memory) wanted.push_back(local | host);
    wanted.push_back(local);
    wanted.push_back(0);
  } else {
    wanted.push_back(host | VK_MEMORY_PROPERTY_HOST_CACHED_BIT);
    wanted.push_back(host);
  }
  for (auto flags : wanted)
    for (uint32_t t = 0; t < props.memoryTypeCount; ++t)
      if ((type_bits & (1u << t)) && (props.memoryTypes[t].propertyFlags & flags) == flags) return t;
  throw VulkanError("no Vulkan memory type fits a " +
                    std::string(kind == MemoryKind::Device ? "device" : "staging") + " buffer on " +
                    profile.name);
}

uint32_t Allocator::create_block(VkDeviceSize size, MemoryKind kind, bool dedicated) {
  VkDevice dev = device_.handle();
  Block b;
  b.size = size;
  b.kind = kind;
  b.dedicated = dedicated;
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = size;
  info.usage = VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  if (kind == MemoryKind::Device)
    info.usage |= VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT |
                  VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  HEATNET_VK_CHECK(vkCreateBuffer(dev, &info, nullptr, &b.buffer));
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(dev, b.buffer, &req);
  VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  alloc.allocationSize = req.size;
  alloc.memoryTypeIndex = memory_type(req.memoryTypeBits, kind);
  VkResult r = vkAllocateMemory(dev, &alloc, nullptr, &b.memory);
  if (r == VK_ERROR_OUT_OF_DEVICE_MEMORY || r == VK_ERROR_OUT_OF_HOST_MEMORY) {
    vkDestroyBuffer(dev, b.buffer, nullptr);
    throw OutOfMemoryError("out of " + std::string(kind == MemoryKind::Device ? "device" : "host") +
                           " memory allocating " + std::to_string(size >> 20) + " MiB on " +
                           device_.profile().name + " (heatnet holds " +
                           std::to_string(stats_.reserved_bytes >> 20) +
                           " MiB): use a smaller batch or crop");
  }
  if (r < 0) vkDestroyBuffer(dev, b.buffer, nullptr);
  HEATNET_VK_CHECK(r);
  HEATNET_VK_CHECK(vkBindBufferMemory(dev, b.buffer, b.memory, 0));
  bool map = kind == MemoryKind::Staging || device_.profile().unified_memory;
  if (map) {
    void* p = nullptr;
    HEATNET_VK_CHECK(vkMapMemory(dev, b.memory, 0, VK_WHOLE_SIZE, 0, &p));
    b.mapped = static_cast<std::byte*>(p);
  }
  stats_.reserved_bytes += size;
  ++stats_.blocks;
  // Reuse an empty slot left by trim() so block indices stay small.
  for (uint32_t i = 0; i < blocks_.size(); ++i)
    if (!blocks_[i].memory) {
      blocks_[i] = b;
      return i;
    }
  blocks_.push_back(b);
  return static_cast<uint32_t>(blocks_.size() - 1);
}

Allocation Allocator::allocate(uint64_t bytes, MemoryKind kind) {
  std::lock_guard lock(mutex_);
  uint32_t c = size_class(std::max<uint64_t>(bytes, 1));
  uint64_t size = class_bytes(c);
  int k = kind == MemoryKind::Device ? 0 : 1;
  ++stats_.allocations;
  auto& lists = free_[k];
  if (lists.size() <= c) lists.resize(c + 1);
  if (!lists[c].empty()) {
    Allocation a = lists[c].back();
    lists[c].pop_back();
    ++stats_.reused;
    stats_.in_use_bytes += size;
    return a;
  }
  Allocation a;
  a.size = size;
  a.size_class = c;
  a.kind = kind;
  if (size > kLargestArenaClass) {
    a.block = create_block(size, kind, true);
    a.offset = 0;
  } else {
    uint32_t& arena = current_arena_[k];
    if (arena == UINT32_MAX || blocks_[arena].used + size > blocks_[arena].size)
      arena = create_block(kArenaBytes, kind, false);
    a.block = arena;
    a.offset = blocks_[arena].used;
    blocks_[arena].used += size;  // class sizes are multiples of 256: offsets stay aligned
  }
  const Block& b = blocks_[a.block];
  a.buffer = b.buffer;
  a.mapped = b.mapped ? b.mapped + a.offset : nullptr;
  stats_.in_use_bytes += size;
  return a;
}

void Allocator::release(const Allocation& a) {
  std::lock_guard lock(mutex_);
  int k = a.kind == MemoryKind::Device ? 0 : 1;
  free_[k][a.size_class].push_back(a);
  stats_.in_use_bytes -= a.size;
}

void Allocator::trim() {
  device_.stream().sync();
  device_.stream().clear_texel_views();  // views may name blocks about to go
  std::lock_guard lock(mutex_);
  for (auto& lists : free_)
    for (auto& list : lists)
      std::erase_if(list, [&](const Allocation& a) {
        Block& b = blocks_[a.block];
        if (!b.dedicated) return false;
        destroy_block(b);
        return true;
      });
}

AllocatorStats Allocator::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

// Buffer ---------------------------------------------------------------------------------

Buffer::Buffer(Device& device, size_t bytes, MemoryKind kind)
    : device_(&device), bytes_(bytes), alloc_(device.allocator().allocate(bytes, kind)) {
  // Quiet-NaN bits in every word: a kernel that leaves an output element unwritten fails the
  // tests' comparisons instead of passing on stale zeros.
  if (device.poison_enabled() && kind == MemoryKind::Device && bytes >= 4)
    device.stream().fill(BufferSpan(*this, 0, bytes / 4 * 4), 0x7fc00000u);
}

Buffer::~Buffer() { device_->allocator().release(alloc_); }

std::shared_ptr<Buffer> Buffer::make(size_t bytes, MemoryKind kind) {
  return std::make_shared<Buffer>(Device::global(), bytes, kind);
}

}  // namespace heatnet::gpu
