// Pooling over chunks of image planes. Max pooling: one lane per output element forward, one per
// stride block of inputs backward, on column/row/plane grids; adaptive average pooling: one
// lane per output forward, per input backward.
#include "heatnet/ops/pooling.hpp"

#include <algorithm>
#include <cstdlib>
#include <initializer_list>
#include <string>

#include "heatnet/gpu/kernel.hpp"
#include "heatnet/gpu/stream.hpp"
#include "ops/chunked_dispatch.hpp"
#include "ops/texel_input.hpp"
#include "ops/op_checks.hpp"
#include "env_switch.hpp"

namespace heatnet::ops {

using namespace detail;

namespace {

struct PoolPush {
  uint32_t count, in_off, out_off, idx_off;
  uint32_t H, W, OH, OW;
  uint32_t kh, kw, sh, sw;
  uint32_t ph, pw, dh, dw;
};

PoolPush geometry(const Shape& in, const Shape& out, const Pool2d& p) {
  return {0, 0, 0, 0, uint32_t(in[2]), uint32_t(in[3]), uint32_t(out[2]), uint32_t(out[3]),
          uint32_t(p.kernel_h), uint32_t(p.kernel_w), uint32_t(p.stride_h), uint32_t(p.stride_w),
          uint32_t(p.pad_h), uint32_t(p.pad_w), uint32_t(p.dilation_h), uint32_t(p.dilation_w)};
}

void check_input_shape(const Shape& in, const char* op) {
  if (in.size() != 4) fail(op, "input must be NCHW (rank 4), got " + shape_string(in));
  if (shape_numel(in) >= (int64_t(1) << 32)) fail(op, "input " + shape_string(in) + " has 2^32 or more elements");
}

// The vec4 stem kernels (max_*_stem.comp): 3x3, stride 2, padding 1, no dilation, an input
// width that is a multiple of 8 (so the output width is a multiple of 4), and windows that
// start on whole vec4s.
bool stem_shape(const PoolPush& g) {
  return g.kh == 3 && g.kw == 3 && g.sh == 2 && g.sw == 2 && g.ph == 1 && g.pw == 1 && g.dh == 1 && g.dw == 1 &&
         g.W % 8 == 0;
}
bool stem_windows(std::initializer_list<uint32_t> offsets) {
  for (uint32_t o : offsets)
    if (o % 4) return false;
  return true;
}

}  // namespace

Shape max_pool2d_output_shape(const Shape& in, const Pool2d& p) {
  const char* op = "max_pool2d";
  check_input_shape(in, op);
  auto axis = [&](int64_t size, int64_t k, int64_t s, int64_t pad, int64_t dil, const char* name) {
    if (k < 1 || s < 1 || dil < 1 || pad < 0)
      fail(op, std::string(name) + ": kernel, stride and dilation must be >= 1 and padding >= 0");
    if (pad > k / 2) fail(op, std::string(name) + ": padding " + std::to_string(pad) + " exceeds half the kernel");
    int64_t span = size + 2 * pad - dil * (k - 1) - 1;
    if (span < 0)
      fail(op, std::string(name) + ": input size " + std::to_string(size) + " is smaller than the dilated kernel");
    return span / s + 1;
  };
  return {in[0], in[1], axis(in[2], p.kernel_h, p.stride_h, p.pad_h, p.dilation_h, "height"),
          axis(in[3], p.kernel_w, p.stride_w, p.pad_w, p.dilation_w, "width")};
}

MaxPoolResult max_pool2d(const Tensor& x, const Pool2d& p) {
  const char* op = "max_pool2d";
  require_nchw(x, op, "x");
  Shape os = max_pool2d_output_shape(x.shape(), p);
  gpu::Device& dev = device_of(x);
  Tensor y(dev, os), idx(dev, os, DType::I32);
  if (!y.numel()) return {y, idx};
  gpu::Kernel& k = dev.kernels().get("pooling/max_forward");
  gpu::Stream& s = dev.stream();
  PoolPush g = geometry(x.shape(), os, p);
  gpu::Kernel* stem = stem_shape(g) ? &dev.kernels().get("pooling/max_forward_stem") : nullptr;
  gpu::Kernel* stem_t = stem_shape(g) ? &dev.kernels().get("pooling/max_forward_stem_texel") : nullptr;
  const uint64_t in_plane = uint64_t(g.H) * g.W, out_plane = uint64_t(g.OH) * g.OW;
  const auto& limits = dev.profile().max_workgroup_count;
  if (g.OH > limits[1]) fail(op, "output height " + std::to_string(g.OH) + " exceeds the device's workgroup count");
  for_each_plane_chunk(dev, uint64_t(os[0] * os[1]), std::max(in_plane, out_plane), op, [&](uint64_t p0, uint64_t np) {
    // Groups: output columns by 64, rows, planes (z, at most the device's limit).
    for_each_chunk(np, limits[2], [&](uint64_t q0, uint64_t nq) {
      Window wx = window(x, (p0 + q0) * in_plane, nq * in_plane), wy = window(y, (p0 + q0) * out_plane, nq * out_plane),
             wi = window(idx, (p0 + q0) * out_plane, nq * out_plane);
      PoolPush push = g;
      push.count = uint32_t(nq * out_plane);
      push.in_off = wx.offset, push.out_off = wy.offset, push.idx_off = wi.offset;
      if (stem && stem_windows({wx.offset, wy.offset, wi.offset})) {  // groups: 8 quads x 8 planes
        push.count = uint32_t(nq);
        const gpu::Groups gs{(g.OW / 4 + 7) / 8, g.OH, uint32_t(nq + 7) / 8};
        if (texel_views_ok({wx.span}, 16))
          s.dispatch(*stem_t, {vec4_texels(wx.span), wy.span, wi.span}, push, gs);
        else
          s.dispatch(*stem, {wx.span, wy.span, wi.span}, push, gs);
      } else {
        s.dispatch(k, {wx.span, wy.span, wi.span}, push, {(g.OW + 63) / 64, g.OH, uint32_t(nq)});
      }
    });
  });
  return {y, idx};
}

Tensor max_pool2d_backward(const Tensor& grad_out, const Tensor& indices, const Shape& input_shape,
                           const Pool2d& p) {
  const char* op = "max_pool2d_backward";
  Shape os = max_pool2d_output_shape(input_shape, p);
  require_f32(grad_out, op, "grad_out");
  if (grad_out.shape() != os)
    fail(op, "grad_out " + shape_string(grad_out.shape()) + " must be " + shape_string(os) + " for input " +
                 shape_string(input_shape));
  if (!indices.defined() || indices.dtype() != DType::I32 || indices.shape() != os)
    fail(op, "indices must be i32 of shape " + shape_string(os));
  gpu::Device& dev = device_of(grad_out);
  Tensor dx(dev, input_shape);
  if (!dx.numel()) return dx;
  gpu::Kernel& k = dev.kernels().get("pooling/max_backward");
  gpu::Stream& s = dev.stream();
  PoolPush g = geometry(input_shape, os, p);
  gpu::Kernel* stem = stem_shape(g) ? &dev.kernels().get("pooling/max_backward_stem") : nullptr;
  gpu::Kernel* stem_t = stem_shape(g) ? &dev.kernels().get("pooling/max_backward_stem_texel") : nullptr;
  const uint64_t in_plane = uint64_t(g.H) * g.W, out_plane = uint64_t(g.OH) * g.OW;
  // Groups: stride blocks of input columns by 64, block rows, planes (z, at most the device's limit).
  const uint32_t block_cols = (g.W + g.sw - 1) / g.sw, block_rows = (g.H + g.sh - 1) / g.sh;
  const auto& limits = dev.profile().max_workgroup_count;
  if (block_rows > limits[1]) fail(op, "input height " + std::to_string(g.H) + " exceeds the device's workgroup count");
  for_each_plane_chunk(dev, uint64_t(os[0] * os[1]), std::max(in_plane, out_plane), op, [&](uint64_t p0, uint64_t np) {
    for_each_chunk(np, limits[2], [&](uint64_t q0, uint64_t nq) {
      Window wd = window(grad_out, (p0 + q0) * out_plane, nq * out_plane),
             wi = window(indices, (p0 + q0) * out_plane, nq * out_plane), wx = window(dx, (p0 + q0) * in_plane, nq * in_plane);
      PoolPush push = g;
      push.count = uint32_t(nq * in_plane);
      push.in_off = wd.offset, push.idx_off = wi.offset, push.out_off = wx.offset;
      if (stem && stem_windows({wd.offset, wi.offset, wx.offset})) {  // a lane: 2 rows x 8 columns of inputs
        push.count = uint32_t(nq);
        const gpu::Groups gs{(g.W / 8 + 7) / 8, g.OH, uint32_t(nq + 7) / 8};
        if (texel_views_ok({wd.span, wi.span}, 16))
          s.dispatch(*stem_t, {vec4_texels(wd.span), gpu::texel(wi.span, VK_FORMAT_R32G32B32A32_SINT), wx.span}, push, gs);
        else
          s.dispatch(*stem, {wd.span, wi.span, wx.span}, push, gs);
      } else {
        s.dispatch(k, {wd.span, wi.span, wx.span}, push, {(block_cols + 63) / 64, block_rows, uint32_t(nq)});
      }
    });
  });
  return dx;
}

Tensor adaptive_avg_pool2d(const Tensor& x, int64_t out_h, int64_t out_w) {
  const char* op = "adaptive_avg_pool2d";
  require_nchw(x, op, "x");
  check_input_shape(x.shape(), op);
  if (out_h < 1 || out_w < 1) fail(op, "output size must be positive");
  if ((x.dim(2) == 0 || x.dim(3) == 0) && x.numel())
    fail(op, "input " + shape_string(x.shape()) + " has an empty spatial size");
  Shape os{x.dim(0), x.dim(1), out_h, out_w};
  gpu::Device& dev = device_of(x);
  Tensor y(dev, os);
  if (!y.numel()) return y;
  gpu::Kernel& k = dev.kernels().get("pooling/adaptive_avg_forward");
  // Widths that are multiples of 4: rows of a bin as vec4s (adaptive_avg_forward_quads.comp, the
  // same bits); HEATNET_POOL_LEGACY=1 keeps the scalar kernel (benchmarks).
  static const bool legacy = detail::env_switch("HEATNET_POOL_LEGACY");
  gpu::Kernel* quads = x.dim(3) % 4 == 0 && !legacy ? &dev.kernels().get("pooling/adaptive_avg_forward_quads") : nullptr;
  gpu::Stream& s = dev.stream();
  PoolPush g{0, 0, 0, 0, uint32_t(x.dim(2)), uint32_t(x.dim(3)), uint32_t(out_h), uint32_t(out_w)};
  {  // each output sums its window: at most (ceil(H / OH) + 1) rows of (ceil(W / OW) + 1)
    const uint64_t wh = (g.H + g.OH - 1) / g.OH + 1, ww = (g.W + g.OW - 1) / g.OW + 1;
    require_loop_trips(wh * (ww + 1), op, "pooling " + shape_string(x.shape()) + " to " + std::to_string(out_h) + "x" +
                                               std::to_string(out_w));
  }
  const uint64_t in_plane = uint64_t(g.H) * g.W, out_plane = uint64_t(g.OH) * g.OW;
  for_each_plane_chunk(dev, uint64_t(os[0] * os[1]), std::max(in_plane, out_plane), op, [&](uint64_t p0, uint64_t np) {
    Window wx = window(x, p0 * in_plane, np * in_plane), wy = window(y, p0 * out_plane, np * out_plane);
    PoolPush push = g;
    push.count = uint32_t(np * out_plane);
    push.in_off = wx.offset, push.out_off = wy.offset;
    const bool vec4_rows = quads && wx.offset % 4 == 0;
    // Through an rgba32f texel view where one is allowed (the same bits; HEATNET_MEM9_LEGACY=1 off).
    const bool texel = vec4_rows && !mem9_legacy() && texel_views_ok({wx.span}, 16);
    gpu::Kernel& kk = texel ? dev.kernels().get("pooling/adaptive_avg_forward_quads_texel") : vec4_rows ? *quads : k;
    if (texel) {
      s.dispatch(kk, {vec4_texels(wx.span), wy.span}, push, s.groups_for(kk, push.count));
      return;
    }
    s.dispatch(kk, {wx.span, wy.span}, push, s.groups_for(kk, push.count));
  });
  return y;
}

Tensor adaptive_avg_pool2d_backward(const Tensor& grad_out, const Shape& input_shape) {
  const char* op = "adaptive_avg_pool2d_backward";
  require_nchw(grad_out, op, "grad_out");
  check_input_shape(input_shape, op);
  if (grad_out.dim(0) != input_shape[0] || grad_out.dim(1) != input_shape[1])
    fail(op, "grad_out " + shape_string(grad_out.shape()) + " does not match input " + shape_string(input_shape));
  gpu::Device& dev = device_of(grad_out);
  Tensor dx(dev, input_shape);
  if (!dx.numel()) return dx;
  gpu::Kernel& k = dev.kernels().get("pooling/adaptive_avg_backward");
  gpu::Stream& s = dev.stream();
  PoolPush g{0, 0, 0, 0, uint32_t(input_shape[2]), uint32_t(input_shape[3]), uint32_t(grad_out.dim(2)),
             uint32_t(grad_out.dim(3))};
  {  // each input visits the outputs whose windows may hold it
    const uint64_t ch = (g.OH + g.H - 1) / g.H + 1, cw = (g.OW + g.W - 1) / g.W + 1;
    require_loop_trips(ch * (cw + 1), op, "the gradient of " + shape_string(input_shape) + " pooled to " +
                                              std::to_string(g.OH) + "x" + std::to_string(g.OW));
  }
  const uint64_t in_plane = uint64_t(g.H) * g.W, out_plane = uint64_t(g.OH) * g.OW;
  for_each_plane_chunk(dev, uint64_t(input_shape[0] * input_shape[1]), std::max(in_plane, out_plane), op,
                       [&](uint64_t p0, uint64_t np) {
                         Window wd = window(grad_out, p0 * out_plane, np * out_plane),
                                wx = window(dx, p0 * in_plane, np * in_plane);
                         PoolPush push = g;
                         push.count = uint32_t(np * in_plane);
                         push.in_off = wd.offset, push.out_off = wx.offset;
                         s.dispatch(k, {wd.span, wx.span}, push, s.groups_for(k, push.count));
                       });
  return dx;
}

}  // namespace heatnet::ops
