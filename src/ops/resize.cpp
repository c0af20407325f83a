// Bilinear resize: the source-coordinate scale is computed on the host in float, exactly as
// PyTorch's area_pixel_compute_scale, and the kernels share one tap computation. The backward
// is two separable gathers (columns, then rows) through a padded buffer of column sums.
#include "heatnet/ops/resize.hpp"

#include <algorithm>
#include <cmath>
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

// bilinear_forward_fused.comp's -DR: output rows a lane.
constexpr uint64_t kFusedRows = 32;
// bilinear_backward_x2.comp's -DR: input rows a lane.
constexpr uint64_t kX2Rows = 16;

struct ResizePush {
  uint32_t count, in_off, out_off, H, W, OH, OW, align_corners;
  float rh, rw;
};

// PyTorch's area_pixel_compute_scale<float>.
float source_scale(int64_t in, int64_t out, bool align_corners, double scale) {
  if (align_corners) return out > 1 ? float(in - 1) / float(out - 1) : 0.0f;
  return scale > 0 ? float(1.0 / scale) : float(in) / float(out);
}

void check_sizes(const Shape& in, int64_t oh, int64_t ow, const char* op) {
  if (in.size() != 4) fail(op, "input must be NCHW (rank 4), got " + shape_string(in));
  if (oh < 1 || ow < 1) fail(op, "output size " + std::to_string(oh) + "x" + std::to_string(ow) + " must be positive");
  if (in[2] < 1 || in[3] < 1) fail(op, "input " + shape_string(in) + " has an empty spatial size");
  if (shape_numel(in) >= (int64_t(1) << 32) || in[0] * in[1] * oh * ow >= (int64_t(1) << 32))
    fail(op, "tensors with 2^32 or more elements are not supported");
}

Tensor forward(const Tensor& x, int64_t oh, int64_t ow, bool align, double sh, double sw) {
  const char* op = "resize_bilinear";
  require_nchw(x, op, "x");
  check_sizes(x.shape(), oh, ow, op);
  gpu::Device& dev = device_of(x);
  Tensor y(dev, {x.dim(0), x.dim(1), oh, ow});
  if (!y.numel()) return y;
  gpu::Kernel& k = dev.kernels().get("resize/bilinear_forward");
  gpu::Stream& s = dev.stream();
  ResizePush g{0, 0, 0, uint32_t(x.dim(2)), uint32_t(x.dim(3)), uint32_t(oh), uint32_t(ow), align ? 1u : 0u,
               source_scale(x.dim(2), oh, align, sh), source_scale(x.dim(3), ow, align, sw)};
  const uint64_t in_plane = uint64_t(g.H) * g.W, out_plane = uint64_t(g.OH) * g.OW;
  const auto& limits = dev.profile().max_workgroup_count;
  if (g.OH > limits[1]) fail(op, "output height " + std::to_string(g.OH) + " exceeds the device's workgroup count");
  // Upsampling both axes with vec4 rows: one pass (bilinear_forward_fused.comp), the bits of the
  // two passes below. HEATNET_RESIZE_LEGACY=1 keeps the two passes (benchmarks, tests; read
  // on every call so a test can compare both).
  const bool fused = g.OH >= g.H && g.OW >= g.W && g.OW % 4 == 0 && g.W % 4 == 0 &&
                     (x.storage()->offset() + x.offset()) % 16 == 0 && !detail::env_switch("HEATNET_RESIZE_LEGACY");
  if (fused) {
    gpu::Kernel& kf = dev.kernels().get("resize/bilinear_forward_fused");
    // An exact x2: row terms from parity selects, one a pair of output rows (-DX2).
    const bool x2 = !align && g.rw == 0.5f && g.rh == 0.5f && g.OW == 2 * g.W && g.OH == 2 * g.H && !texel_round6_legacy();
    gpu::Kernel& kft = dev.kernels().get(x2 ? "resize/bilinear_forward_fused_texel_x2" : "resize/bilinear_forward_fused_texel");
    // ... and two output quads a lane (bilinear_forward_x2.comp: three loads for two row terms).
    const bool pairs = x2 && !mem13_legacy();
    gpu::Kernel* kx2 = pairs ? &dev.kernels().get("resize/bilinear_forward_x2_texel") : nullptr;
    const uint64_t lanes = uint64_t(g.OW / 4) * ((g.OH + kFusedRows - 1) / kFusedRows);
    const uint32_t pair_groups = uint32_t((uint64_t(g.W / 4) * ((g.OH + kFusedRows - 1) / kFusedRows) + 63) / 64);
    if ((lanes + 63) / 64 > limits[0]) fail(op, "output " + std::to_string(g.OH) + "x" + std::to_string(g.OW) + " exceeds the device's workgroup count");
    for_each_plane_chunk(dev, uint64_t(x.dim(0) * x.dim(1)), std::max(in_plane, out_plane), op, [&](uint64_t p0, uint64_t np) {
      for_each_chunk(np, limits[2], [&](uint64_t q0, uint64_t nq) {
        Window wx = window(x, (p0 + q0) * in_plane, nq * in_plane), wy = window(y, (p0 + q0) * out_plane, nq * out_plane);
        if (wx.offset % 4 != 0 || wy.offset % 4 != 0) fail(op, "internal: unaligned resize window");
        ResizePush push = g;
        push.count = uint32_t(nq);  // planes
        push.in_off = wx.offset, push.out_off = wy.offset;
        if (pairs && texel_views_ok({wx.span}, 16))
          s.dispatch(*kx2, {vec4_texels(wx.span), wy.span}, push, {pair_groups, 1, uint32_t(nq)});
        else if (texel_views_ok({wx.span}, 16))
          s.dispatch(kft, {vec4_texels(wx.span), wy.span}, push, {uint32_t((lanes + 63) / 64), 1, uint32_t(nq)});
        else
          s.dispatch(kf, {wx.span, wy.span}, push, {uint32_t((lanes + 63) / 64), 1, uint32_t(nq)});
      });
    });
    return y;
  }
  if (g.OH >= g.H) {
    // Upsampling rows: two separable passes (bilinear_forward_cols/rows.comp) through the row
    // terms of every input row at the output width, four output columns a lane. Downsampling
    // keeps the one-pass kernel, which would otherwise make row terms nothing reads.
    gpu::Kernel& cols = dev.kernels().get("resize/bilinear_forward_cols");
    gpu::Kernel& rows = dev.kernels().get("resize/bilinear_forward_rows");
    gpu::Kernel* rows4 = g.OW % 4 == 0 ? &dev.kernels().get("resize/bilinear_forward_rows_vec4") : nullptr;
    const uint32_t quads = (g.OW + 3) / 4;
    const uint64_t planes = uint64_t(x.dim(0) * x.dim(1)), t_plane = uint64_t(g.H) * quads * 4;
    Tensor t(dev, {int64_t(planes), int64_t(g.H), int64_t(quads) * 4});  // row terms, rows padded to vec4s
    for_each_plane_chunk(dev, planes, std::max({in_plane, out_plane, t_plane}), op, [&](uint64_t p0, uint64_t np) {
      // Groups: 8 column quads by 8 planes; input rows (first pass), output row quads (second).
      for_each_chunk(np, limits[2], [&](uint64_t q0, uint64_t nq) {
        Window wx = window(x, (p0 + q0) * in_plane, nq * in_plane), wt = window(t, (p0 + q0) * t_plane, nq * t_plane),
               wy = window(y, (p0 + q0) * out_plane, nq * out_plane);
        ResizePush push = g;
        push.count = uint32_t(nq);  // planes
        push.in_off = wx.offset, push.out_off = wt.offset;
        s.dispatch(cols, {wx.span, wt.span}, push, {(quads + 7) / 8, g.H, uint32_t(nq + 7) / 8});
        push.in_off = wt.offset, push.out_off = wy.offset;
        s.dispatch(rows4 && wy.offset % 4 == 0 ? *rows4 : rows, {wt.span, wy.span}, push,
                   {(quads + 7) / 8, (g.OH + 3) / 4, uint32_t(nq + 7) / 8});
      });
    });
    return y;
  }
  for_each_plane_chunk(dev, uint64_t(x.dim(0) * x.dim(1)), std::max(in_plane, out_plane), op,
                       [&](uint64_t p0, uint64_t np) {
                         // Groups: output columns by 64, rows, planes (z, at most the device's limit).
                         for_each_chunk(np, limits[2], [&](uint64_t q0, uint64_t nq) {
                           Window wx = window(x, (p0 + q0) * in_plane, nq * in_plane),
                                  wy = window(y, (p0 + q0) * out_plane, nq * out_plane);
                           ResizePush push = g;
                           push.count = uint32_t(nq * out_plane);
                           push.in_off = wx.offset, push.out_off = wy.offset;
                           s.dispatch(k, {wx.span, wy.span}, push, {uint32_t((g.OW + 63) / 64), g.OH, uint32_t(nq)});
                         });
                       });
  return y;
}

}  // namespace

Tensor resize_bilinear(const Tensor& x, int64_t out_h, int64_t out_w, bool align_corners) {
  return forward(x, out_h, out_w, align_corners, 0, 0);
}

Tensor resize_bilinear_scale(const Tensor& x, double scale_h, double scale_w, bool align_corners) {
  require_nchw(x, "resize_bilinear_scale", "x");
  if (!(scale_h > 0) || !(scale_w > 0)) fail("resize_bilinear_scale", "scale factors must be positive");
  int64_t oh = int64_t(std::floor(double(x.dim(2)) * scale_h)), ow = int64_t(std::floor(double(x.dim(3)) * scale_w));
  return forward(x, oh, ow, align_corners, scale_h, scale_w);
}

namespace {

// The backward of an exact x2 upsampling in one pass on CPU devices (bilinear_backward_x2.comp:
// the two passes' sums without their column-sum buffer); false where it does not apply.
bool backward_x2(const Tensor& grad_out, const Tensor& dx, const ResizePush& g, const char* op) {
  if (g.align_corners || g.rh != 0.5f || g.rw != 0.5f || g.OH != 2 * g.H || g.OW != 2 * g.W || g.W % 4 != 0 ||
      texel_round6_legacy())
    return false;
  gpu::Device& dev = device_of(grad_out);
  const auto& limits = dev.profile().max_workgroup_count;
  const uint64_t planes = uint64_t(dx.dim(0) * dx.dim(1)), in_plane = uint64_t(g.H) * g.W, out_plane = uint64_t(g.OH) * g.OW;
  const uint64_t lanes = uint64_t(g.W / 4) * ((g.H + kX2Rows - 1) / kX2Rows);
  if ((lanes + 63) / 64 > limits[0]) return false;
  // Every window must take a texel view and start on a vec4, else the two passes run.
  bool ok = true;
  for_each_plane_chunk(dev, planes, out_plane, op, [&](uint64_t p0, uint64_t np) {
    for_each_chunk(np, limits[2], [&](uint64_t q0, uint64_t nq) {
      Window wd = window(grad_out, (p0 + q0) * out_plane, nq * out_plane), wx = window(dx, (p0 + q0) * in_plane, nq * in_plane);
      ok = ok && wd.offset % 4 == 0 && wx.offset % 4 == 0 && texel_views_ok({wd.span}, 16);
    });
  });
  if (!ok) return false;
  gpu::Kernel& k = dev.kernels().get("resize/bilinear_backward_x2");
  gpu::Stream& s = dev.stream();
  for_each_plane_chunk(dev, planes, out_plane, op, [&](uint64_t p0, uint64_t np) {
    for_each_chunk(np, limits[2], [&](uint64_t q0, uint64_t nq) {
      Window wd = window(grad_out, (p0 + q0) * out_plane, nq * out_plane), wx = window(dx, (p0 + q0) * in_plane, nq * in_plane);
      ResizePush push = g;
      push.count = uint32_t(nq);  // planes
      push.in_off = wd.offset, push.out_off = wx.offset;
      s.dispatch(k, {vec4_texels(wd.span), wx.span}, push, {uint32_t((lanes + 63) / 64), 1, uint32_t(nq)});
    });
  });
  return true;
}

}  // namespace

Tensor resize_bilinear_backward(const Tensor& grad_out, const Shape& input_shape, bool align_corners,
                                double scale_h, double scale_w) {
  const char* op = "resize_bilinear_backward";
  require_nchw(grad_out, op, "grad_out");
  const int64_t oh = grad_out.dim(2), ow = grad_out.dim(3);
  check_sizes(input_shape, oh, ow, op);
  if (grad_out.dim(0) != input_shape[0] || grad_out.dim(1) != input_shape[1])
    fail(op, "grad_out " + shape_string(grad_out.shape()) + " does not match input " + shape_string(input_shape));
  gpu::Device& dev = device_of(grad_out);
  Tensor dx(dev, input_shape);
  if (!dx.numel()) return dx;
  gpu::Kernel& cols = dev.kernels().get("resize/bilinear_backward_cols");
  gpu::Kernel& rows = dev.kernels().get("resize/bilinear_backward_rows");
  // The vec4 variants read dy and write dx four floats a load, where rows and windows allow.
  const bool vec4_rows = ow % 4 == 0 && input_shape[3] % 4 == 0;
  gpu::Kernel* cols4 = vec4_rows ? &dev.kernels().get("resize/bilinear_backward_cols_vec4") : nullptr;
  gpu::Kernel* rows4 = vec4_rows ? &dev.kernels().get("resize/bilinear_backward_rows_vec4") : nullptr;
  gpu::Kernel* cols4t = vec4_rows ? &dev.kernels().get("resize/bilinear_backward_cols_vec4_texel") : nullptr;
  gpu::Kernel* rows4t = vec4_rows ? &dev.kernels().get("resize/bilinear_backward_rows_vec4_texel") : nullptr;
  if (vec4_rows && !texel_round6_legacy()) {
    cols4t = &dev.kernels().get("resize/bilinear_backward_cols_vec4_texel_skip");
    rows4t = &dev.kernels().get("resize/bilinear_backward_rows_vec4_texel_exact");
  }
  gpu::Stream& s = dev.stream();
  ResizePush g{0, 0, 0, uint32_t(input_shape[2]), uint32_t(input_shape[3]), uint32_t(oh), uint32_t(ow),
               align_corners ? 1u : 0u, source_scale(input_shape[2], oh, align_corners, scale_h),
               source_scale(input_shape[3], ow, align_corners, scale_w)};
  if (backward_x2(grad_out, dx, g, op)) return dx;
  // Two separable passes (bilinear_backward_cols/rows.comp): a lane of the first visits the
  // candidate output columns of four input columns (`candidates`: 2 / scale + 6 a side for
  // one, 3 / scale more for the other three), a lane of the second the candidate output rows.
  auto span = [](float scale, uint32_t out, double extra) {
    return scale <= 0.0f ? uint64_t(out) : std::min<uint64_t>(out, uint64_t(std::ceil((2.0 + extra) / scale)) + 7);
  };
  const uint64_t trips = std::max(span(g.rw, g.OW, 3.0), span(g.rh, g.OH, 0.0));
  require_loop_trips(trips, op,
                     "the gradient of " + shape_string(input_shape) + " resized to " + std::to_string(oh) + "x" +
                         std::to_string(ow));
  const uint32_t W4 = (g.W + 3) / 4 * 4, quads = W4 / 4;
  const auto& limits = dev.profile().max_workgroup_count;
  if (std::max(quads, g.H) > limits[1])
    fail(op, "input " + shape_string(input_shape) + " exceeds the device's workgroup count");
  const uint64_t planes = uint64_t(input_shape[0] * input_shape[1]);
  const uint64_t in_plane = uint64_t(g.H) * g.W, out_plane = uint64_t(g.OH) * g.OW, t_plane = uint64_t(g.OH) * W4;
  Tensor t(dev, {int64_t(planes), int64_t(g.OH), int64_t(W4)});  // the column sums, rows padded to vec4s
  for_each_plane_chunk(dev, planes, std::max({in_plane, out_plane, t_plane}), op, [&](uint64_t p0, uint64_t np) {
    // Groups: 8 quads of output rows by 8 planes, column quads for the columns; 8 column quads
    // by 8 planes, input rows for the rows.
    for_each_chunk(np, limits[2], [&](uint64_t q0, uint64_t nq) {
      Window wd = window(grad_out, (p0 + q0) * out_plane, nq * out_plane),
             wt = window(t, (p0 + q0) * t_plane, nq * t_plane), wx = window(dx, (p0 + q0) * in_plane, nq * in_plane);
      ResizePush push = g;
      push.count = uint32_t(nq);  // planes
      push.in_off = wd.offset, push.out_off = wt.offset;
      const bool v4 = vec4_rows && wd.offset % 4 == 0 && wx.offset % 4 == 0;
      const gpu::Groups gc{(g.OH + 31) / 32, quads, uint32_t(nq + 7) / 8};
      if (v4 && texel_views_ok({wd.span}, 16))
        s.dispatch(*cols4t, {vec4_texels(wd.span), wt.span}, push, gc);
      else
        s.dispatch(v4 ? *cols4 : cols, {wd.span, wt.span}, push, gc);
      push.count = uint32_t(nq);  // planes
      push.in_off = wt.offset, push.out_off = wx.offset;
      const gpu::Groups gr{(quads + 7) / 8, g.H, uint32_t(nq + 7) / 8};
      if (v4 && texel_views_ok({wt.span}, 16))
        s.dispatch(*rows4t, {vec4_texels(wt.span), wx.span}, push, gr);
      else
        s.dispatch(v4 ? *rows4 : rows, {wt.span, wx.span}, push, gr);
    });
  });
  return dx;
}

}  // namespace heatnet::ops
