// Pointwise activations: one chunked kernel per (function, direction); PReLU's weight
// gradient is a per-channel reduction.
#include "heatnet/ops/activation.hpp"

#include <string>

#include "heatnet/gpu/kernel.hpp"
#include "heatnet/gpu/stream.hpp"
#include "heatnet/ops/elementwise.hpp"
#include "heatnet/ops/reduce.hpp"
#include "ops/channel_reduce.hpp"
#include "ops/chunked_dispatch.hpp"
#include "ops/op_checks.hpp"
#include "ops/sample_grid.hpp"
#include "ops/texel_input.hpp"

namespace heatnet::ops {

using namespace detail;

namespace {

struct PointwisePush {
  uint32_t count, x_off, dy_off, w_off, o_off, base, inner, channels, per_channel;
  float slope;
};

// o = f(x) or f'(x) * dy over x's elements; `w` is PReLU's weight (undefined otherwise).
Tensor pointwise(const char* kernel, const Tensor& x, const Tensor* dy, const Tensor& w, float slope,
                 NCInner d, bool per_channel) {
  gpu::Device& dev = device_of(x);
  Tensor out(dev, x.shape());
  const uint32_t lanes = vec4_ready({&x, &out, dy ? dy : &x}, per_channel ? d.inner : 4) ? 4 : 1;
  gpu::Kernel& k = dev.kernels().get(std::string(kernel) + (lanes == 4 ? "_vec4" : ""));
  gpu::Stream& s = dev.stream();
  const Window ww = w.defined() ? window(w) : Window{};
  auto chunk = [&](uint64_t first, uint64_t count, const gpu::Groups* grid) {
    Window wx = window(x, first, count), wo = window(out, first, count);
    Window wd = dy ? window(*dy, first, count) : Window{};
    const uint32_t n = uint32_t(count / lanes);
    PointwisePush p{n, wx.offset / lanes, wd.offset / lanes, ww.offset, wo.offset / lanes, uint32_t(first),
                    uint32_t(d.inner), uint32_t(d.c), per_channel ? 1u : 0u, slope};
    // The vec4 kernels read x, dy and w through texel views where every window allows one.
    const bool texel = lanes == 4 && texel_views_ok({wx.span, dy ? wd.span : wx.span}, 16) &&
                       (!w.defined() || texel_views_ok({ww.span}, 4));
    if (texel && grid) {  // per-channel PReLU: see ops/sample_grid.hpp
      gpu::Kernel& kg = dev.kernels().get(std::string(kernel) + "_vec4_texel_grid");
      if (dy) s.dispatch(kg, {vec4_texels(wx.span), vec4_texels(wd.span), float_texels(ww.span), wo.span}, p, *grid);
      else s.dispatch(kg, {vec4_texels(wx.span), float_texels(ww.span), wo.span}, p, *grid);
    } else if (texel) {
      gpu::Kernel& kt = dev.kernels().get(std::string(kernel) + "_vec4_texel");
      const gpu::Arg xa = vec4_texels(wx.span);
      if (dy && w.defined()) s.dispatch(kt, {xa, vec4_texels(wd.span), float_texels(ww.span), wo.span}, p, s.groups_for(k, n));
      else if (dy) s.dispatch(kt, {xa, vec4_texels(wd.span), wo.span}, p, s.groups_for(k, n));
      else if (w.defined()) s.dispatch(kt, {xa, float_texels(ww.span), wo.span}, p, s.groups_for(k, n));
      else s.dispatch(kt, {xa, wo.span}, p, s.groups_for(k, n));
    } else if (dy && w.defined()) s.dispatch(k, {wx.span, wd.span, ww.span, wo.span}, p, s.groups_for(k, n));
    else if (dy) s.dispatch(k, {wx.span, wd.span, wo.span}, p, s.groups_for(k, n));
    else if (w.defined()) s.dispatch(k, {wx.span, ww.span, wo.span}, p, s.groups_for(k, n));
    else s.dispatch(k, {wx.span, wo.span}, p, s.groups_for(k, n));
  };
  const bool grid = per_channel && lanes == 4 &&
                    for_each_sample_grid(dev, d, [&](uint64_t first, uint64_t count, gpu::Groups g) { chunk(first, count, &g); });
  if (!grid)
    for_each_chunk(uint64_t(x.numel()), chunk_elements(dev), [&](uint64_t first, uint64_t count) { chunk(first, count, nullptr); });
  return out;
}

void check_x(const Tensor& x, const char* op) {
  require_f32(x, op, "x");
  check_u32(x, op);
}
void check_grad(const Tensor& g, const Tensor& x, const char* op) {
  check_x(x, op);
  require_f32(g, op, "grad_out");
  require_same_shape(g, x, op, "grad_out", "x");
}

// PReLU layout: whether the weight is per channel, and the channel split of x.
bool prelu_per_channel(const Tensor& x, const Tensor& w, const char* op, NCInner& d) {
  require_f32(w, op, "weight");
  if (w.numel() == 1 && w.rank() <= 1) {
    d = x.rank() >= 2 ? nc_inner(x, op, "x") : NCInner{1, 1, 1};
    return false;
  }
  d = nc_inner(x, op, "x");
  if (w.rank() != 1 || uint64_t(w.dim(0)) != d.c)
    fail(op, "weight " + shape_string(w.shape()) + " must be [1] or [" + std::to_string(d.c) + "] for x " +
                 shape_string(x.shape()));
  return true;
}

}  // namespace

Tensor relu(const Tensor& x) {
  check_x(x, "relu");
  return pointwise("activation/relu", x, nullptr, {}, 0.0f, {1, 1, 1}, false);
}
Tensor relu_backward(const Tensor& grad_out, const Tensor& x) {
  check_grad(grad_out, x, "relu_backward");
  return pointwise("activation/relu_backward", x, &grad_out, {}, 0.0f, {1, 1, 1}, false);
}

Tensor leaky_relu(const Tensor& x, float negative_slope) {
  check_x(x, "leaky_relu");
  return pointwise("activation/leaky_relu", x, nullptr, {}, negative_slope, {1, 1, 1}, false);
}
Tensor leaky_relu_backward(const Tensor& grad_out, const Tensor& x, float negative_slope) {
  check_grad(grad_out, x, "leaky_relu_backward");
  return pointwise("activation/leaky_relu_backward", x, &grad_out, {}, negative_slope, {1, 1, 1}, false);
}

Tensor prelu(const Tensor& x, const Tensor& weight) {
  check_x(x, "prelu");
  NCInner d;
  bool per_channel = prelu_per_channel(x, weight, "prelu", d);
  return pointwise("activation/prelu", x, nullptr, weight, 0.0f, d, per_channel);
}

PReluGrads prelu_backward(const Tensor& grad_out, const Tensor& x, const Tensor& weight) {
  const char* op = "prelu_backward";
  check_grad(grad_out, x, op);
  NCInner d;
  bool per_channel = prelu_per_channel(x, weight, op, d);
  Tensor dx = pointwise("activation/prelu_backward", x, &grad_out, weight, 0.0f, d, per_channel);
  // dw = sum of x * dy where x <= 0: per channel, then over channels for a shared slope.
  Tensor xs = x.rank() >= 2 ? x : x.reshape({1, 1, -1});
  Tensor gs = x.rank() >= 2 ? grad_out : grad_out.reshape({1, 1, -1});
  Tensor dw = channel_reduce(ChannelSum::PreluGrad, xs, gs, {}, 1.0f, op);
  if (!per_channel) dw = sum(dw);
  return {dx, dw.reshape(weight.shape())};
}

}  // namespace heatnet::ops
