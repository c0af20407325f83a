#pragma once
// Per-channel elementwise kernels on a (4096-float block of a plane, channel, sample) grid:
// the channel is the workgroup's y, so no lane divides (llvmpipe runs a lane's integer
// division, even of a uniform value, as 8 scalar divisions a SIMD vector). Used by batch
// norm's apply kernels (-DPLANE_GRID, -DPLANE_ROWS) and PReLU (-DPLANE_GRID); the host picks
// the grid kernels only where texel views apply (CPU devices), else chunks by samples.
#include <algorithm>
#include <cstdint>

#include "heatnet/gpu/stream.hpp"
#include "ops/chunked_dispatch.hpp"
#include "ops/op_checks.hpp"
#include "ops/texel_input.hpp"

namespace heatnet::ops::detail {

// Samples one dispatch of the grid may take: whole samples whose windows fit a binding and
// planes of whole 4096-float blocks; 0 where it does not fit (or HEATNET_TEXEL_ROUND6_LEGACY=1).
inline uint64_t plane_grid_samples(const gpu::Device& dev, NCInner d) {
  const auto& lim = dev.profile().max_workgroup_count;
  if (texel_round6_legacy() || d.c == 0 || d.inner == 0 || d.inner % 4096 || d.inner / 4096 > lim[0] || d.c > lim[1])
    return 0;
  return std::min<uint64_t>(window_limit(dev) / (d.c * d.inner * 4), lim[2]);
}

// Calls f(first, count, grid) (in elements) over chunks of whole samples; false (and no call)
// where the grid does not apply.
template <class F>
bool for_each_sample_grid(const gpu::Device& dev, NCInner d, F&& f) {
  const uint64_t per = plane_grid_samples(dev, d);
  if (!per) return false;
  for_each_chunk(d.n, per, [&](uint64_t n0, uint64_t nn) {
    f(n0 * d.c * d.inner, nn * d.c * d.inner, gpu::Groups{uint32_t(d.inner / 4096), uint32_t(d.c), uint32_t(nn)});
  });
  return true;
}

// The same over planes of whole vec4s (those the grid above does not take: under or not a
// multiple of 4096 floats), for the -DPLANE_ROWS kernels: 64 vec4s a group, grid
// (ceil(inner / 256), C, samples).
template <class F>
bool for_each_sample_rows(const gpu::Device& dev, NCInner d, F&& f) {
  const auto& lim = dev.profile().max_workgroup_count;
  if (texel_round6_legacy() || d.c == 0 || d.inner == 0 || d.inner % 4 || (d.inner + 255) / 256 > lim[0] ||
      d.c > lim[1])
    return false;
  const uint64_t per = std::min<uint64_t>(window_limit(dev) / (d.c * d.inner * 4), lim[2]);
  if (!per) return false;
  for_each_chunk(d.n, per, [&](uint64_t n0, uint64_t nn) {
    f(n0 * d.c * d.inner, nn * d.c * d.inner, gpu::Groups{uint32_t((d.inner + 255) / 256), uint32_t(d.c), uint32_t(nn)});
  });
  return true;
}

}  // namespace heatnet::ops::detail
