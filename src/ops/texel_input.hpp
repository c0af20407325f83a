#pragma once
// Read-only kernel inputs through storage texel buffers (issue 3): llvmpipe inlines imageLoad
// on a storage texel buffer, while it loads a per-lane storage-buffer value lane by lane, so
// the -DTEXEL variants of memory-bound kernels read their inputs through texel views (the same
// values, so the same bits). A view needs an offset aligned to minTexelBufferOffsetAlignment,
// a size that is whole texels and at most maxTexelBufferElements; where a window breaks one,
// or with HEATNET_TEXEL_LEGACY=1 (read on every call: the oracle of the bit tests and of
// before/after runs), the storage-buffer kernels run. Only on CPU devices (lavapipe), whose
// loads this is about; GPUs keep the storage-buffer kernels, as for conv2d's texel GEMMs.
#include <algorithm>
#include <cstdint>
#include <initializer_list>

#include "heatnet/gpu/buffer.hpp"
#include "heatnet/gpu/device.hpp"
#include "heatnet/gpu/stream.hpp"
#include "ops/env_switch.hpp"

namespace heatnet::ops::detail {

inline bool texel_legacy() { return env_switch("HEATNET_TEXEL_LEGACY"); }
// HEATNET_TEXEL_ROUND6_LEGACY=1 keeps the fifth round's texel kernels where the sixth replaced
// them (before/after runs within the texel path; read on every call).
inline bool texel_round6_legacy() { return env_switch("HEATNET_TEXEL_ROUND6_LEGACY"); }
// HEATNET_MEM9_LEGACY=1 keeps the kernels the ninth (memory-bandwidth) round replaced
// (adaptive average pooling, cross entropy's denominator, the Gaussian blurs; read on every call).
inline bool mem9_legacy() { return env_switch("HEATNET_MEM9_LEGACY"); }
// HEATNET_MEM13_LEGACY=1 keeps the kernels the thirteenth (memory-bandwidth) round replaced
// (central difference along y, the exact x2 resize forward, the fused filters' edge lanes;
// read on every call).
inline bool mem13_legacy() { return env_switch("HEATNET_MEM13_LEGACY"); }
// HEATNET_MEM14_LEGACY=1 keeps the kernels the fourteenth round replaced (the grid-sample local
// input gradient's stores, groups and rest dispatch; the fused filters' stores; the padded x
// pass's uniform-buffer taps; read on every call).
inline bool mem14_legacy() { return env_switch("HEATNET_MEM14_LEGACY"); }

// Whether `s` can be viewed as texels of `texel_bytes` (16: rgba32f, 4: r32f).
inline bool texel_view_ok(const gpu::BufferSpan& s, uint64_t texel_bytes) {
  const gpu::DeviceProfile& p = s.buffer->device().profile();
  if (!p.is_cpu) return false;
  const uint64_t align = std::max<uint64_t>(p.texel_offset_alignment, 1);
  return (s.buffer->offset() + s.offset) % align == 0 && s.bytes % texel_bytes == 0 &&
         s.bytes / texel_bytes <= p.max_texel_elements;
}
inline bool texel_views_ok(std::initializer_list<gpu::BufferSpan> spans, uint64_t texel_bytes) {
  if (texel_legacy()) return false;
  for (const gpu::BufferSpan& s : spans)
    if (!texel_view_ok(s, texel_bytes)) return false;
  return true;
}
inline gpu::Arg vec4_texels(const gpu::BufferSpan& s) { return gpu::texel(s, VK_FORMAT_R32G32B32A32_SFLOAT); }
inline gpu::Arg float_texels(const gpu::BufferSpan& s) { return gpu::texel(s, VK_FORMAT_R32_SFLOAT); }

}  // namespace heatnet::ops::detail
