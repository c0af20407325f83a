// Batch norm: per-channel statistics with deterministic two-pass reductions (mean, then the
// centred sum of squares, which stays accurate when |mean| >> std), then one elementwise pass.
#include "heatnet/ops/batchnorm.hpp"

#include <cstdlib>
#include <string>

#include "heatnet/gpu/kernel.hpp"
#include "heatnet/gpu/stream.hpp"
#include "heatnet/ops/elementwise.hpp"
#include "ops/channel_reduce.hpp"
#include "ops/chunked_dispatch.hpp"
#include "ops/op_checks.hpp"
#include "ops/sample_grid.hpp"
#include "ops/texel_input.hpp"
#include "env_switch.hpp"

namespace heatnet::ops {

using namespace detail;

namespace {

struct FinalizePush {
  uint32_t channels, mean_off, var_off, w_off, rm_off, rv_off;
  float eps, momentum, unbias;
};
struct ApplyPush {
  uint32_t count, x_off, y_off, mean_off, bias_off, base, inner, channels;
};
struct BackFinalizePush {
  uint32_t channels, invstd_off, w_off;
  float inv_count;
};
struct BackApplyPush {
  uint32_t count, dy_off, x_off, dx_off, mean_off, base, inner, channels;
};

// The *_group apply kernels take each workgroup's channel (one for all its 256 lanes of four
// vec4s: the same formula, the parameters loaded once for four vec4s, no per-lane division)
// when every group lies inside one channel: planes and chunks that are multiples of 4096
// floats. HEATNET_BN_LEGACY=1 keeps a lane a vec4 (benchmarks).
bool group_channel(uint64_t inner, uint64_t chunk) {
  static const bool legacy = detail::env_switch("HEATNET_BN_LEGACY");
  return !legacy && inner % 4096 == 0 && chunk % 4096 == 0;
}

// weight/bias default to 1/0 when undefined (affine=false).
Tensor param_or(const Tensor& x, const Tensor& p, uint64_t c, float value, const char* op, const char* name) {
  if (p.defined()) {
    require_channel_vector(p, c, op, name);
    return p;
  }
  Tensor t(device_of(x), Shape{int64_t(c)});
  fill(t, value);
  return t;
}

// y = (x - mean) * scale + bias, chunked.
Tensor apply(const Tensor& x, const Tensor& mean, const Tensor& scale_c, const Tensor& bias, NCInner d) {
  gpu::Device& dev = device_of(x);
  Tensor y(dev, x.shape());
  const uint32_t lanes = vec4_ready({&x, &y}, d.inner) ? 4 : 1;
  const bool group = lanes == 4 && group_channel(d.inner, chunk_elements(dev));
  gpu::Kernel& k = dev.kernels().get(group ? "batchnorm/apply_vec4_group" : lanes == 4 ? "batchnorm/apply_vec4" : "batchnorm/apply");
  gpu::Kernel& kt = dev.kernels().get("batchnorm/apply_vec4_group_texel");
  gpu::Stream& s = dev.stream();
  Window wm = window(mean), wb = window(bias);
  gpu::Kernel& kp = dev.kernels().get(group ? "batchnorm/apply_vec4_plane_texel" : "batchnorm/apply_vec4_rows_texel");
  auto chunk = [&](uint64_t first, uint64_t count, const gpu::Groups* grid) {
    Window wx = window(x, first, count), wy = window(y, first, count);
    const uint32_t n = uint32_t(count / lanes);
    ApplyPush p{n, wx.offset / lanes, wy.offset / lanes, wm.offset, wb.offset, uint32_t(first), uint32_t(d.inner),
                uint32_t(d.c)};
    const bool tx = lanes == 4 && texel_views_ok({wx.span}, 16);
    if (tx && grid)
      s.dispatch(kp, {vec4_texels(wx.span), wm.span, scale_c.span(), wb.span, wy.span}, p, *grid);
    else if (tx && group)
      s.dispatch(kt, {vec4_texels(wx.span), wm.span, scale_c.span(), wb.span, wy.span}, p, s.groups_for(k, n / 4));
    else
      s.dispatch(k, {wx.span, wm.span, scale_c.span(), wb.span, wy.span}, p, s.groups_for(k, group ? n / 4 : n));
  };
  auto gridded = [&](uint64_t first, uint64_t count, gpu::Groups grid) { chunk(first, count, &grid); };
  if (!(lanes == 4 && (group ? for_each_sample_grid(dev, d, gridded) : for_each_sample_rows(dev, d, gridded))))
    for_each_chunk(uint64_t(x.numel()), chunk_elements(dev), [&](uint64_t first, uint64_t count) { chunk(first, count, nullptr); });
  return y;
}

NCInner check_input(const Tensor& x, const char* op) {
  require_f32(x, op, "x");
  check_u32(x, op);
  NCInner d = nc_inner(x, op, "x");
  if (d.c == 0) fail(op, "x has no channels");
  return d;
}

// invstd = 1 / sqrt(running_var + eps) and scale = weight * invstd, per channel.
void eval_scale(const Tensor& weight, const Tensor& running_var, float eps, NCInner d, const Tensor& invstd,
                const Tensor& scale_c) {
  gpu::Device& dev = device_of(running_var);
  gpu::Stream& s = dev.stream();
  Window ww = window(weight), rv = window(running_var);
  FinalizePush p{uint32_t(d.c), 0, rv.offset, ww.offset, 0, 0, eps, 0.0f, 1.0f};
  gpu::Kernel& k = dev.kernels().get("batchnorm/finalize_eval");
  s.dispatch(k, {rv.span, ww.span, invstd.span(), scale_c.span()}, p, s.groups_for(k, d.c));
}

}  // namespace

BatchNormResult batch_norm_train(const Tensor& x, const Tensor& weight, const Tensor& bias,
                                 const Tensor& running_mean, const Tensor& running_var, float momentum, float eps) {
  const char* op = "batch_norm_train";
  NCInner d = check_input(x, op);
  const uint64_t count = d.n * d.inner;
  if (count < 2)
    fail(op, "expected more than 1 value per channel when training, got input " + shape_string(x.shape()));
  Tensor w = param_or(x, weight, d.c, 1.0f, op, "weight");
  Tensor b = param_or(x, bias, d.c, 0.0f, op, "bias");
  const bool update = running_mean.defined() || running_var.defined();
  if (update) {
    require_channel_vector(running_mean, d.c, op, "running_mean");
    require_channel_vector(running_var, d.c, op, "running_var");
  }
  gpu::Device& dev = device_of(x);
  gpu::Stream& s = dev.stream();
  const float inv_count = float(1.0 / double(count));
  Tensor mean = channel_reduce(ChannelSum::Sum, x, {}, {}, inv_count, op);
  Tensor var = channel_reduce(ChannelSum::SqDev, x, {}, mean, inv_count, op);  // biased
  Tensor invstd(dev, {int64_t(d.c)}), scale_c(dev, {int64_t(d.c)});
  Window ww = window(w);
  FinalizePush p{uint32_t(d.c), 0, 0, ww.offset, 0, 0, eps, momentum, float(double(count) / double(count - 1))};
  if (update) {
    Window rm = window(running_mean), rv = window(running_var);
    p.rm_off = rm.offset;
    p.rv_off = rv.offset;
    gpu::Kernel& k = dev.kernels().get("batchnorm/finalize_train");
    s.dispatch(k, {var.span(), ww.span, invstd.span(), scale_c.span(), mean.span(), rm.span, rv.span}, p,
               s.groups_for(k, d.c));
  } else {
    gpu::Kernel& k = dev.kernels().get("batchnorm/finalize_eval");
    s.dispatch(k, {var.span(), ww.span, invstd.span(), scale_c.span()}, p, s.groups_for(k, d.c));
  }
  return {apply(x, mean, scale_c, b, d), mean, invstd};
}

Tensor batch_norm_eval(const Tensor& x, const Tensor& weight, const Tensor& bias, const Tensor& running_mean,
                       const Tensor& running_var, float eps) {
  const char* op = "batch_norm_eval";
  NCInner d = check_input(x, op);
  Tensor w = param_or(x, weight, d.c, 1.0f, op, "weight");
  Tensor b = param_or(x, bias, d.c, 0.0f, op, "bias");
  require_channel_vector(running_mean, d.c, op, "running_mean");
  require_channel_vector(running_var, d.c, op, "running_var");
  gpu::Device& dev = device_of(x);
  Tensor invstd(dev, {int64_t(d.c)}), scale_c(dev, {int64_t(d.c)});
  eval_scale(w, running_var, eps, d, invstd, scale_c);
  return apply(x, running_mean, scale_c, b, d);
}

BatchNormGrads batch_norm_backward(const Tensor& grad_out, const Tensor& x, const Tensor& weight,
                                   const Tensor& saved_mean, const Tensor& saved_invstd) {
  const char* op = "batch_norm_backward";
  NCInner d = check_input(x, op);
  require_f32(grad_out, op, "grad_out");
  require_same_shape(grad_out, x, op, "grad_out", "x");
  require_channel_vector(saved_mean, d.c, op, "saved_mean");
  require_channel_vector(saved_invstd, d.c, op, "saved_invstd");
  Tensor w = param_or(x, weight, d.c, 1.0f, op, "weight");
  gpu::Device& dev = device_of(x);
  gpu::Stream& s = dev.stream();
  const uint64_t count = d.n * d.inner;
  auto [sum_dy, sum_dot] = channel_sum_and_dotdev(x, grad_out, saved_mean, op);
  Tensor dw(dev, {int64_t(d.c)}), db(dev, {int64_t(d.c)}), coef(dev, {int64_t(d.c), 4});
  Window wi = window(saved_invstd), ww = window(w);
  gpu::Kernel& fk = dev.kernels().get("batchnorm/backward_finalize");
  s.dispatch(fk, {sum_dy.span(), sum_dot.span(), wi.span, ww.span, dw.span(), db.span(), coef.span()},
             BackFinalizePush{uint32_t(d.c), wi.offset, ww.offset, count ? float(1.0 / double(count)) : 0.0f},
             s.groups_for(fk, d.c));
  Tensor dx(dev, x.shape());
  const uint32_t lanes = vec4_ready({&grad_out, &x, &dx}, d.inner) ? 4 : 1;
  const bool group = lanes == 4 && group_channel(d.inner, chunk_elements(dev));
  gpu::Kernel& k = dev.kernels().get(group       ? "batchnorm/backward_apply_vec4_group"
                                     : lanes == 4 ? "batchnorm/backward_apply_vec4"
                                                  : "batchnorm/backward_apply");
  gpu::Kernel& kt = dev.kernels().get("batchnorm/backward_apply_vec4_group_texel");
  gpu::Kernel& kp = dev.kernels().get(group ? "batchnorm/backward_apply_vec4_plane_texel" : "batchnorm/backward_apply_vec4_rows_texel");
  Window wm = window(saved_mean);
  auto chunk = [&](uint64_t first, uint64_t len, const gpu::Groups* grid) {
    Window wdy = window(grad_out, first, len), wx = window(x, first, len), wdx = window(dx, first, len);
    const uint32_t n = uint32_t(len / lanes);
    BackApplyPush p{n, wdy.offset / lanes, wx.offset / lanes, wdx.offset / lanes, wm.offset, uint32_t(first),
                    uint32_t(d.inner), uint32_t(d.c)};
    const bool tx = lanes == 4 && texel_views_ok({wdy.span, wx.span}, 16);
    if (tx && grid)
      s.dispatch(kp, {vec4_texels(wdy.span), vec4_texels(wx.span), wm.span, coef.span(), wdx.span}, p, *grid);
    else if (tx && group)
      s.dispatch(kt, {vec4_texels(wdy.span), vec4_texels(wx.span), wm.span, coef.span(), wdx.span}, p, s.groups_for(k, n / 4));
    else
      s.dispatch(k, {wdy.span, wx.span, wm.span, coef.span(), wdx.span}, p, s.groups_for(k, group ? n / 4 : n));
  };
  auto gridded = [&](uint64_t first, uint64_t len, gpu::Groups grid) { chunk(first, len, &grid); };
  if (!(lanes == 4 && (group ? for_each_sample_grid(dev, d, gridded) : for_each_sample_rows(dev, d, gridded))))
    for_each_chunk(uint64_t(x.numel()), chunk_elements(dev), [&](uint64_t first, uint64_t len) { chunk(first, len, nullptr); });
  return {dx, dw, db};
}

BatchNormGrads batch_norm_eval_backward(const Tensor& grad_out, const Tensor& x, const Tensor& weight,
                                        const Tensor& running_mean, const Tensor& running_var, float eps) {
  const char* op = "batch_norm_eval_backward";
  NCInner d = check_input(x, op);
  require_f32(grad_out, op, "grad_out");
  require_same_shape(grad_out, x, op, "grad_out", "x");
  require_channel_vector(running_mean, d.c, op, "running_mean");
  require_channel_vector(running_var, d.c, op, "running_var");
  Tensor w = param_or(x, weight, d.c, 1.0f, op, "weight");
  gpu::Device& dev = device_of(x);
  Tensor invstd(dev, {int64_t(d.c)}), scale_c(dev, {int64_t(d.c)});
  eval_scale(w, running_var, eps, d, invstd, scale_c);
  Tensor dot = channel_reduce(ChannelSum::DotDev, x, grad_out, running_mean, 1.0f, op);
  return {mul(grad_out, scale_c), mul(dot, invstd), channel_reduce(ChannelSum::Sum, grad_out, {}, {}, 1.0f, op)};
}

}  // namespace heatnet::ops
