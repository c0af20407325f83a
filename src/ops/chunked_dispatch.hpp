#pragma once
// Binding windows for op kernels. One binding may not exceed maxStorageBufferRange (128 MiB on
// lavapipe), and a binding's offset must be aligned, while tensors may be any size and start at
// any element. So kernels bind an aligned window and take the element offset into it as a push
// constant; elementwise kernels walk big tensors in element chunks, per-plane kernels
// (pooling, resize, per-channel reductions) in chunks of whole (n, c) image planes.
#include <algorithm>
#include <bit>
#include <initializer_list>
#include <cstdint>
#include <string>

#include "heatnet/error.hpp"
#include "heatnet/gpu/buffer.hpp"
#include "heatnet/gpu/device.hpp"
#include "heatnet/tensor/tensor.hpp"

namespace heatnet::ops::detail {

// An aligned byte range of a tensor's storage and the element index of the first wanted
// element inside it.
struct Window {
  gpu::BufferSpan span;
  uint32_t offset = 0;
};

inline gpu::Device& device_of(const Tensor& t) { return t.storage()->device(); }

// Elements [first, first + count) of a float/int32 tensor as a window.
inline Window window(const Tensor& t, uint64_t first, uint64_t count) {
  gpu::Buffer& buf = *t.storage();
  const uint64_t align = std::max<uint64_t>(device_of(t).profile().storage_offset_alignment, 4);
  const uint64_t esize = dtype_bytes(t.dtype());
  uint64_t begin = buf.offset() + t.offset() + first * esize;  // absolute, as the Stream checks
  uint64_t aligned = begin / align * align;
  uint64_t lead = begin - aligned;
  // At least one element so even an unused (empty) argument binds a valid range.
  uint64_t bytes = lead + std::max<uint64_t>(count, 1) * esize;
  return {gpu::BufferSpan(buf, aligned - buf.offset(), std::min(bytes, buf.size() - (aligned - buf.offset()))),
          static_cast<uint32_t>(lead / esize)};
}
inline Window window(const Tensor& t) { return window(t, 0, static_cast<uint64_t>(t.numel())); }

// Test hook: a smaller chunk so tests exercise the chunked paths with small tensors (0 = off).
inline uint64_t& chunk_override() {
  static uint64_t value = 0;
  return value;
}

// Bytes one window may span, leaving room for the alignment lead.
inline uint64_t window_limit(const gpu::Device& dev) {
  const auto& p = dev.profile();
  uint64_t limit = p.max_storage_range - std::max<uint64_t>(p.storage_offset_alignment, 4);
  if (chunk_override()) limit = std::min(limit, chunk_override() * 4);
  return limit;
}

// Elements per chunk for elementwise kernels: a power of two, so chunk starts stay aligned
// and reduction blocks never straddle two chunks.
inline uint64_t chunk_elements(const gpu::Device& dev) { return std::bit_floor(window_limit(dev) / 4); }

// Calls f(first, count) over [0, n) in chunks of at most `chunk` elements.
template <class F>
void for_each_chunk(uint64_t n, uint64_t chunk, F&& f) {
  for (uint64_t first = 0; first < n; first += chunk) f(first, std::min(chunk, n - first));
}

// Calls f(first, count) over [0, planes) image planes (n*C + c) in chunks whose windows fit:
// `plane_elements` is the largest plane (in 4-byte elements) of any tensor the kernel binds.
template <class F>
void for_each_plane_chunk(const gpu::Device& dev, uint64_t planes, uint64_t plane_elements, const char* op, F&& f) {
  const uint64_t limit = window_limit(dev), bytes = plane_elements * 4;
  if (bytes > limit)
    throw Error(std::string(op) + ": one image plane takes " + std::to_string(bytes) +
                " bytes, more than one binding may span (" + std::to_string(limit) + ")");
  for_each_chunk(planes, std::max<uint64_t>(1, limit / std::max<uint64_t>(bytes, 1)), f);
}

// Whether an elementwise kernel may use its VEC4 variant (four floats a lane, see
// shaders/common/hn_lanes.glsl): every tensor starts on a 16-byte boundary and holds whole
// vec4s, and for per-channel kernels `inner` is a multiple of 4 so no lane spans two
// channels. Chunk starts are powers of two, so windows then start on whole vec4s too.
inline bool vec4_ready(std::initializer_list<const Tensor*> tensors, uint64_t inner = 4) {
  if (inner % 4) return false;
  for (const Tensor* t : tensors)
    if ((t->storage()->offset() + t->offset()) % 16 || t->numel() % 4) return false;
  return true;
}

// Kernels index with 32-bit integers.
inline void check_u32(const Tensor& t, const char* op) {
  if (static_cast<uint64_t>(t.numel()) >= (uint64_t(1) << 32))
    throw Error(std::string(op) + ": tensor of shape " + shape_string(t.shape()) + " has 2^32 or more elements");
}

}  // namespace heatnet::ops::detail
