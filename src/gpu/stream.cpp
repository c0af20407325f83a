#include "heatnet/gpu/stream.hpp"

#include <algorithm>
#include <cstring>
#include <string>

#include "gpu/vk_check.hpp"
#include "heatnet/error.hpp"
#include "heatnet/gpu/device.hpp"
#include "heatnet/gpu/kernel.hpp"

namespace heatnet::gpu {

namespace {

constexpr VkPipelineStageFlags kWorkStages =
    VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;
constexpr VkAccessFlags kWrites = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
constexpr VkAccessFlags kAccesses = kWrites | VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT;
constexpr size_t kMaxTrackedRanges = 64;  // beyond this a barrier is cheaper than the scan
constexpr size_t kMaxTexelViews = 4096;
constexpr uint64_t kStagingChunk = 32ull << 20;

uint32_t format_bytes(VkFormat f) {
  switch (f) {
    case VK_FORMAT_R8_UINT: case VK_FORMAT_R8_SINT: case VK_FORMAT_R8_UNORM: return 1;
    case VK_FORMAT_R16_SFLOAT: case VK_FORMAT_R16_UINT: case VK_FORMAT_R16_SINT: return 2;
    case VK_FORMAT_R32_SFLOAT: case VK_FORMAT_R32_UINT: case VK_FORMAT_R32_SINT:
    case VK_FORMAT_R8G8B8A8_UNORM: case VK_FORMAT_R8G8B8A8_UINT: case VK_FORMAT_R16G16_SFLOAT:
      return 4;
    case VK_FORMAT_R32G32_SFLOAT: case VK_FORMAT_R32G32_UINT: case VK_FORMAT_R32G32_SINT:
    case VK_FORMAT_R16G16B16A16_SFLOAT:
      return 8;
    case VK_FORMAT_R32G32B32A32_SFLOAT: case VK_FORMAT_R32G32B32A32_UINT:
    case VK_FORMAT_R32G32B32A32_SINT:
      return 16;
    default: return 0;
  }
}

bool overlaps(uint64_t b0, uint64_t e0, uint64_t b1, uint64_t e1) { return b0 < e1 && b1 < e0; }

}  // namespace

Stream::Stream(Device& device) : device_(device) {
  VkCommandPoolCreateInfo info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  info.queueFamilyIndex = device.queue_family();
  HEATNET_VK_CHECK(vkCreateCommandPool(device.handle(), &info, nullptr, &pool_));
}

Stream::~Stream() {
  VkDevice dev = device_.handle();
  try {
    flush();
  } catch (...) {
  }
  vkDeviceWaitIdle(dev);
  clear_texel_views();
  auto destroy = [&](Batch& b) {
    if (b.queries) vkDestroyQueryPool(dev, b.queries, nullptr);
  };
  for (auto& b : in_flight_) destroy(b);
  for (auto& b : spare_) destroy(b);
  destroy(current_);
  vkDestroyCommandPool(dev, pool_, nullptr);
}

void Stream::clear_texel_views() {
  for (auto& [key, view] : views_) vkDestroyBufferView(device_.handle(), view, nullptr);
  views_.clear();
}

void Stream::begin_if_needed() {
  if (recording_) return;
  VkDevice dev = device_.handle();
  if (!spare_.empty()) {
    current_ = std::move(spare_.back());
    spare_.pop_back();
    HEATNET_VK_CHECK(vkResetCommandBuffer(current_.cmd, 0));
  } else {
    current_ = Batch{};
    VkCommandBufferAllocateInfo info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    info.commandPool = pool_;
    info.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    info.commandBufferCount = 1;
    HEATNET_VK_CHECK(vkAllocateCommandBuffers(dev, &info, &current_.cmd));
  }
  current_.serial = submitted_ + 1;
  current_.query_names.clear();
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  HEATNET_VK_CHECK(vkBeginCommandBuffer(current_.cmd, &begin));
  if (device_.profiling_enabled() && device_.profile().timestamp_period_ns > 0) {
    max_queries_ = 2 * submit_every_;
    if (!current_.queries) {
      VkQueryPoolCreateInfo q{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
      q.queryType = VK_QUERY_TYPE_TIMESTAMP;
      q.queryCount = max_queries_;
      HEATNET_VK_CHECK(vkCreateQueryPool(dev, &q, nullptr, &current_.queries));
    }
    vkCmdResetQueryPool(current_.cmd, current_.queries, 0, max_queries_);
  }
  recording_ = true;
  in_batch_ = 0;
  bound_ = VK_NULL_HANDLE;
  // Earlier command buffers on the queue are ordered but not made visible: one barrier at the
  // start of each batch covers every hazard across batches.
  VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER, nullptr, kWrites, kAccesses};
  vkCmdPipelineBarrier(current_.cmd, kWorkStages, kWorkStages, 0, 1, &mb, 0, nullptr, 0, nullptr);
  reads_.clear();
  writes_.clear();
}

void Stream::barrier() {
  VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER, nullptr, kWrites, kAccesses};
  vkCmdPipelineBarrier(current_.cmd, kWorkStages, kWorkStages, 0, 1, &mb, 0, nullptr, 0, nullptr);
  reads_.clear();
  writes_.clear();
  ++stats_.barriers;
}

bool Stream::conflicts(const BufferSpan& s, bool writes) const {
  VkBuffer vb = s.buffer->handle();
  uint64_t b0 = s.buffer->offset() + s.offset, e0 = b0 + s.bytes;
  for (const Range& w : writes_)
    if (w.buffer == vb && overlaps(b0, e0, w.begin, w.end)) return true;  // read or write after write
  if (writes)
    for (const Range& r : reads_)
      if (r.buffer == vb && overlaps(b0, e0, r.begin, r.end)) return true;  // write after read
  return false;
}

void Stream::touch(const BufferSpan& s, bool reads, bool writes) {
  Range r{s.buffer->handle(), s.buffer->offset() + s.offset, s.buffer->offset() + s.offset + s.bytes};
  if (reads) reads_.push_back(r);
  if (writes) writes_.push_back(r);
  s.buffer->mark_used(current_.serial);
}

void Stream::dispatch_raw(const Kernel& k, std::span<const Arg> args, const void* push,
                          uint32_t push_bytes, Groups groups) {
  const ShaderInterface& in = k.interface();
  const DeviceProfile& profile = device_.profile();
  auto fail = [&](const std::string& what) { throw KernelMismatchError("kernel '" + k.name() + "': " + what); };
  if (args.size() != in.bindings.size()) {
    std::string expected;
    for (const auto& b : in.bindings)
      expected += (expected.empty() ? "" : ", ") + std::to_string(b.binding) + " " + b.name;
    fail("the shader has " + std::to_string(in.bindings.size()) + " bindings (" + expected +
         ") but the dispatch gave " + std::to_string(args.size()));
  }
  if (push_bytes != in.push_constant_bytes)
    fail("the shader's push-constant block is " + std::to_string(in.push_constant_bytes) +
         " bytes but the dispatch gave " + std::to_string(push_bytes));
  for (int a = 0; a < 3; ++a) {
    uint32_t g = a == 0 ? groups.x : a == 1 ? groups.y : groups.z;
    if (g > profile.max_workgroup_count[a])
      fail("group count " + std::to_string(g) + " exceeds the device limit " +
           std::to_string(profile.max_workgroup_count[a]));
  }
  for (size_t i = 0; i < args.size(); ++i) {
    const BindingInfo& b = in.bindings[i];
    const Arg& arg = args[i];
    std::string which = "binding " + std::to_string(b.binding) + " (" + b.name + ")";
    if (!arg.span.buffer) fail(which + " has no buffer");
    if (arg.span.buffer->kind() != MemoryKind::Device) fail(which + " is a staging buffer");
    if (arg.span.bytes == 0) fail(which + " is an empty range");
    if (arg.span.offset + arg.span.bytes > arg.span.buffer->size())
      fail(which + " range ends past its buffer's " + std::to_string(arg.span.buffer->size()) + " bytes");
    bool is_texel = b.type == BindingType::UniformTexel || b.type == BindingType::StorageTexel;
    if (is_texel != (arg.texel_format != VK_FORMAT_UNDEFINED))
      fail(which + " is a " + binding_type_name(b.type) +
           (is_texel ? " but no texel format was given" : " but a texel format was given"));
    uint64_t offset = arg.span.buffer->offset() + arg.span.offset;
    if (is_texel) {
      uint32_t fb = format_bytes(arg.texel_format);
      if (!fb) fail(which + " uses a texel format heatnet does not know");
      if (arg.span.bytes % fb) fail(which + " range is not a whole number of texels");
      if (arg.span.bytes / fb > profile.max_texel_elements)
        fail(which + " has " + std::to_string(arg.span.bytes / fb) + " texels; the device allows " +
             std::to_string(profile.max_texel_elements) + " (split the work)");
      if (offset % profile.texel_offset_alignment) fail(which + " offset is not texel-aligned");
    } else {
      const bool storage = b.type == BindingType::StorageBuffer;
      uint64_t limit = storage ? profile.max_storage_range : profile.max_uniform_range;
      if (arg.span.bytes > limit)
        fail(which + " range of " + std::to_string(arg.span.bytes) + " bytes exceeds the device's " +
             std::to_string(limit) + " (split the work into chunks)");
      if (offset % (storage ? profile.storage_offset_alignment : profile.uniform_offset_alignment))
        fail(which + " offset is not aligned");
    }
  }
  if (groups.x == 0 || groups.y == 0 || groups.z == 0) return;

  // Room in the texel-view cache for this dispatch's views, made before anything is recorded:
  // views may be referenced by recorded work, so it is drained before the cache is dropped
  // (dropping it halfway through the bindings would free the views already written and
  // record the rest into a new command buffer).
  size_t texel_args = 0;
  for (const Arg& a : args) texel_args += a.texel_format != VK_FORMAT_UNDEFINED;
  if (texel_args && views_.size() + texel_args > kMaxTexelViews) {
    sync();
    clear_texel_views();
  }
  begin_if_needed();
  // Hazards: this dispatch's writes against everything touched since the last barrier, its
  // reads against what was written.
  bool hazard = reads_.size() + writes_.size() > kMaxTrackedRanges;
  for (size_t i = 0; i < args.size() && !hazard; ++i) hazard = conflicts(args[i].span, in.bindings[i].writes);
  if (hazard) barrier();
  for (size_t i = 0; i < args.size(); ++i) touch(args[i].span, in.bindings[i].reads, in.bindings[i].writes);

  VkCommandBuffer cmd = current_.cmd;
  if (bound_ != k.pipeline()) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, k.pipeline());
    bound_ = k.pipeline();
  }
  constexpr size_t kMaxBindings = 16;
  if (args.size() > kMaxBindings) fail("more than 16 bindings");
  VkWriteDescriptorSet writes[kMaxBindings];
  VkDescriptorBufferInfo infos[kMaxBindings];
  VkBufferView views[kMaxBindings];
  for (size_t i = 0; i < args.size(); ++i) {
    const BindingInfo& b = in.bindings[i];
    const BufferSpan& s = args[i].span;
    VkWriteDescriptorSet& w = writes[i];
    w = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstBinding = b.binding;
    w.descriptorCount = 1;
    switch (b.type) {
      case BindingType::StorageBuffer:
      case BindingType::UniformBuffer:
        infos[i] = {s.buffer->handle(), s.buffer->offset() + s.offset, s.bytes};
        w.descriptorType = b.type == BindingType::StorageBuffer ? VK_DESCRIPTOR_TYPE_STORAGE_BUFFER
                                                                : VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
        w.pBufferInfo = &infos[i];
        break;
      case BindingType::UniformTexel:
      case BindingType::StorageTexel:
        views[i] = texel_view(s, args[i].texel_format);
        w.descriptorType = b.type == BindingType::UniformTexel ? VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER
                                                               : VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER;
        w.pTexelBufferView = &views[i];
        break;
    }
  }
  if (!args.empty())
    device_.push_descriptor_fn()(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, k.layout(), 0,
                                 static_cast<uint32_t>(args.size()), writes);
  if (push_bytes) vkCmdPushConstants(cmd, k.layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes, push);
  bool timed = current_.queries && current_.query_names.size() * 2 + 2 <= max_queries_;
  uint32_t q = static_cast<uint32_t>(current_.query_names.size() * 2);
  if (timed) vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, current_.queries, q);
  vkCmdDispatch(cmd, groups.x, groups.y, groups.z);
  if (timed) {
    vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, current_.queries, q + 1);
    current_.query_names.push_back(k.name());
  }
  ++stats_.dispatches;
  if (++in_batch_ >= submit_every_) flush();
}

Groups Stream::groups_for(const Kernel& k, uint64_t count) const {
  uint64_t local = k.local_size()[0];
  uint64_t groups = (count + local - 1) / local;
  uint64_t max_x = device_.profile().max_workgroup_count[0];
  if (groups <= max_x) return {static_cast<uint32_t>(std::max<uint64_t>(groups, 1)), 1, 1};
  uint64_t y = (groups + max_x - 1) / max_x;
  uint64_t x = (groups + y - 1) / y;
  return {static_cast<uint32_t>(x), static_cast<uint32_t>(y), 1};
}

VkBufferView Stream::texel_view(const BufferSpan& s, VkFormat format) {
  auto key = std::tuple(s.buffer->handle(), s.buffer->offset() + s.offset, s.bytes, format);
  auto it = views_.find(key);
  if (it != views_.end()) return it->second;
  VkBufferViewCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
  info.buffer = s.buffer->handle();
  info.format = format;
  info.offset = s.buffer->offset() + s.offset;
  info.range = s.bytes;
  VkBufferView view = VK_NULL_HANDLE;
  HEATNET_VK_CHECK(vkCreateBufferView(device_.handle(), &info, nullptr, &view));
  views_.emplace(key, view);
  return view;
}

void Stream::copy(const BufferSpan& src, const BufferSpan& dst) {
  if (src.bytes != dst.bytes)
    throw Error("Stream::copy: source has " + std::to_string(src.bytes) + " bytes, destination " +
                std::to_string(dst.bytes));
  if (src.offset + src.bytes > src.buffer->size() || dst.offset + dst.bytes > dst.buffer->size())
    throw Error("Stream::copy: range ends past its buffer");
  if (src.bytes == 0) return;
  begin_if_needed();
  VkBuffer s = src.buffer->handle(), d = dst.buffer->handle();
  uint64_t s0 = src.buffer->offset() + src.offset, d0 = dst.buffer->offset() + dst.offset;
  if (reads_.size() + writes_.size() > kMaxTrackedRanges || conflicts(src, false) || conflicts(dst, true)) barrier();
  touch(src, true, false);
  touch(dst, false, true);
  VkBufferCopy region{s0, d0, src.bytes};
  vkCmdCopyBuffer(current_.cmd, s, d, 1, &region);
  ++stats_.copies;
  if (++in_batch_ >= submit_every_) flush();
}

void Stream::fill(const BufferSpan& dst, uint32_t word) {
  if (dst.bytes % 4 || dst.offset % 4) throw Error("Stream::fill: range must be whole 32-bit words");
  if (dst.bytes == 0) return;
  begin_if_needed();
  VkBuffer d = dst.buffer->handle();
  uint64_t d0 = dst.buffer->offset() + dst.offset;
  if (reads_.size() + writes_.size() > kMaxTrackedRanges || conflicts(dst, true)) barrier();
  touch(dst, false, true);
  vkCmdFillBuffer(current_.cmd, d, d0, dst.bytes, word);
  ++stats_.copies;
  if (++in_batch_ >= submit_every_) flush();
}

void Stream::upload(const BufferSpan& dst, const void* src) {
  if (dst.offset + dst.bytes > dst.buffer->size()) throw Error("upload: range ends past its buffer");
  if (dst.bytes == 0) return;
  if (std::byte* p = dst.buffer->mapped()) {
    wait_for(dst.buffer->last_use());
    std::memcpy(p + dst.offset, src, dst.bytes);
    return;
  }
  // Two staging buffers alternate so the host fills one while the queue drains the other.
  uint64_t chunk = std::min(dst.bytes, kStagingChunk);
  Buffer staging[2] = {Buffer(device_, chunk, MemoryKind::Staging), Buffer(device_, chunk, MemoryKind::Staging)};
  const auto* from = static_cast<const std::byte*>(src);
  int which = 0;
  for (uint64_t off = 0; off < dst.bytes; off += chunk, which ^= 1) {
    uint64_t n = std::min(chunk, dst.bytes - off);
    Buffer& s = staging[which];
    wait_for(s.last_use());
    std::memcpy(s.mapped(), from + off, n);
    copy(BufferSpan(s, 0, n), dst.sub(off, n));
  }
}

void Stream::download(const BufferSpan& src, void* dst) {
  if (src.offset + src.bytes > src.buffer->size()) throw Error("download: range ends past its buffer");
  if (src.bytes == 0) return;
  if (const std::byte* p = src.buffer->mapped()) {
    wait_for(src.buffer->last_use());
    std::memcpy(dst, p + src.offset, src.bytes);
    return;
  }
  uint64_t chunk = std::min(src.bytes, kStagingChunk);
  Buffer staging[2] = {Buffer(device_, chunk, MemoryKind::Staging), Buffer(device_, chunk, MemoryKind::Staging)};
  auto* to = static_cast<std::byte*>(dst);
  // Copy chunk i+1 on the queue while the host reads chunk i.
  uint64_t chunks = (src.bytes + chunk - 1) / chunk;
  auto record = [&](uint64_t i) {
    uint64_t off = i * chunk, n = std::min(chunk, src.bytes - off);
    copy(src.sub(off, n), BufferSpan(staging[i & 1], 0, n));
    flush();
  };
  record(0);
  for (uint64_t i = 0; i < chunks; ++i) {
    uint64_t off = i * chunk, n = std::min(chunk, src.bytes - off);
    Buffer& s = staging[i & 1];
    uint64_t ready = s.last_use();
    if (i + 1 < chunks) record(i + 1);
    wait_for(ready);
    std::memcpy(to + off, s.mapped(), n);
  }
}

void Stream::flush() {
  if (!recording_) return;
  // Make the batch's writes visible to the host for downloads from mapped memory.
  VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER, nullptr, kWrites, VK_ACCESS_HOST_READ_BIT};
  vkCmdPipelineBarrier(current_.cmd, kWorkStages, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0,
                       nullptr);
  HEATNET_VK_CHECK(vkEndCommandBuffer(current_.cmd));
  VkTimelineSemaphoreSubmitInfo timeline{VK_STRUCTURE_TYPE_TIMELINE_SEMAPHORE_SUBMIT_INFO};
  timeline.signalSemaphoreValueCount = 1;
  timeline.pSignalSemaphoreValues = &current_.serial;
  VkSemaphore sem = device_.timeline();
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.pNext = &timeline;
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &current_.cmd;
  submit.signalSemaphoreCount = 1;
  submit.pSignalSemaphores = &sem;
  recording_ = false;
  HEATNET_VK_CHECK(vkQueueSubmit(device_.queue(), 1, &submit, VK_NULL_HANDLE));
  submitted_ = current_.serial;
  in_flight_.push_back(std::move(current_));
  current_ = Batch{};
  ++stats_.submits;
  recycle(device_.completed_serial());
}

void Stream::recycle(uint64_t done) {
  for (auto it = in_flight_.begin(); it != in_flight_.end();) {
    if (it->serial <= done) {
      collect_timings(*it);
      spare_.push_back(std::move(*it));
      it = in_flight_.erase(it);
    } else {
      ++it;
    }
  }
}

void Stream::wait_for(uint64_t serial) {
  if (serial == 0) return;
  if (serial > submitted_) flush();
  device_.wait_serial(serial);
  recycle(serial);
}

void Stream::sync() {
  flush();
  wait_for(submitted_);
  ++stats_.syncs;
  device_.check_validation();
}

void Stream::collect_timings(Batch& b) {
  if (!b.queries || b.query_names.empty()) return;
  uint32_t n = static_cast<uint32_t>(b.query_names.size() * 2);
  std::vector<uint64_t> ticks(n);
  HEATNET_VK_CHECK(vkGetQueryPoolResults(device_.handle(), b.queries, 0, n, n * sizeof(uint64_t), ticks.data(),
                                         sizeof(uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  double period = device_.profile().timestamp_period_ns;
  for (size_t i = 0; i < b.query_names.size(); ++i) {
    auto& t = timings_[b.query_names[i]];
    ++t.count;
    t.total_ms += static_cast<double>(ticks[2 * i + 1] - ticks[2 * i]) * period * 1e-6;
  }
  b.query_names.clear();
}

}  // namespace heatnet::gpu
