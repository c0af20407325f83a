// Dropout2d: one chunked kernel serves forward and backward (both multiply by the mask).
#include "heatnet/ops/dropout.hpp"

#include <string>

#include "heatnet/gpu/kernel.hpp"
#include "heatnet/gpu/stream.hpp"
#include "ops/chunked_dispatch.hpp"
#include "ops/op_checks.hpp"

namespace heatnet::ops {

using namespace detail;

namespace {

struct DropoutPush {
  uint32_t count, x_off, o_off, base, inner, seed_lo, seed_hi, threshold;
  float scale;
};

Tensor apply_mask(const Tensor& x, float p, uint64_t seed, const char* op) {
  require_f32(x, op, "x");
  check_u32(x, op);
  NCInner d = nc_inner(x, op, "x");
  if (!(p >= 0.0f && p <= 1.0f)) fail(op, "p = " + std::to_string(p) + " must lie in [0, 1]");
  gpu::Device& dev = device_of(x);
  Tensor out(dev, x.shape());
  const uint32_t lanes = vec4_ready({&x, &out}, d.inner) ? 4 : 1;
  gpu::Kernel& k = dev.kernels().get(lanes == 4 ? "dropout/dropout2d_vec4" : "dropout/dropout2d");
  gpu::Stream& s = dev.stream();
  // p = 1 drops everything; 1 / (1 - p) would be inf.
  const float keep_scale = p < 1.0f ? 1.0f / (1.0f - p) : 0.0f;
  for_each_chunk(uint64_t(x.numel()), chunk_elements(dev), [&](uint64_t first, uint64_t count) {
    Window wx = window(x, first, count), wo = window(out, first, count);
    const uint32_t n = uint32_t(count / lanes);
    DropoutPush push{n, wx.offset / lanes, wo.offset / lanes, uint32_t(first), uint32_t(d.inner),
                     uint32_t(seed), uint32_t(seed >> 32), dropout_threshold(p), keep_scale};
    s.dispatch(k, {wx.span, wo.span}, push, s.groups_for(k, n));
  });
  return out;
}

}  // namespace

Tensor dropout2d(const Tensor& x, float p, uint64_t seed, bool training) {
  if (!training) {
    require_f32(x, "dropout2d", "x");
    return x.clone();
  }
  return apply_mask(x, p, seed, "dropout2d");
}

Tensor dropout2d_backward(const Tensor& grad_out, float p, uint64_t seed) {
  return apply_mask(grad_out, p, seed, "dropout2d_backward");
}

}  // namespace heatnet::ops
