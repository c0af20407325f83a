// Elementwise arithmetic, fills and sums. Flat kernels walk the tensor in element chunks so
// no binding exceeds the device's storage range.
#include "heatnet/ops/elementwise.hpp"

#include <bit>
#include <cmath>

#include "heatnet/gpu/kernel.hpp"
#include "heatnet/gpu/stream.hpp"
#include "ops/channel_reduce.hpp"
#include "ops/chunked_dispatch.hpp"
#include "ops/texel_input.hpp"
#include "ops/op_checks.hpp"

namespace heatnet::ops {

using namespace detail;

namespace {

struct BinaryPush {
  uint32_t count, a_off, b_off, o_off, base, inner, channels;
};
struct AffinePush {
  uint32_t count, x_off, o_off;
  float scale, shift;
};

Tensor binary(const char* op, const char* family_op, const Tensor& a, const Tensor& b) {
  require_f32(a, op, "a");
  require_f32(b, op, "b");
  check_u32(a, op);
  const bool same = a.shape() == b.shape();
  NCInner d{1, 1, 1};
  if (!same) {
    bool channel_vector = false;
    if (a.rank() >= 2) {
      d = nc_inner(a, op, "a");
      channel_vector = uint64_t(b.numel()) == d.c &&
                       (b.rank() == 1 || (b.rank() == a.rank() && b.dim(0) == 1 && uint64_t(b.dim(1)) == d.c));
    }
    if (!channel_vector)
      fail(op, "b " + shape_string(b.shape()) + " must have a's shape " + shape_string(a.shape()) +
                   " or be a per-channel [C] or [1, C, 1, ...] vector");
  }
  gpu::Device& dev = device_of(a);
  Tensor out(dev, a.shape());
  if (!out.numel()) return out;
  const uint32_t lanes = vec4_ready({&a, &out, same ? &b : &a}, same ? 4 : d.inner) ? 4 : 1;
  std::string name = std::string("elementwise/") + family_op + (same ? "" : "_channel") + (lanes == 4 ? "_vec4" : "");
  gpu::Kernel& k = dev.kernels().get(name);
  gpu::Stream& s = dev.stream();
  const Window whole_b = same ? Window{} : window(b);
  for_each_chunk(uint64_t(a.numel()), chunk_elements(dev), [&](uint64_t first, uint64_t count) {
    Window wa = window(a, first, count), wo = window(out, first, count);
    Window wb = same ? window(b, first, count) : whole_b;
    const uint32_t n = uint32_t(count / lanes);
    BinaryPush p{n, wa.offset / lanes, same ? wb.offset / lanes : wb.offset, wo.offset / lanes, uint32_t(first),
                 uint32_t(d.inner), uint32_t(d.c)};
    if (same && lanes == 4 && texel_views_ok({wa.span, wb.span}, 16))
      s.dispatch(dev.kernels().get(name + "_texel"), {vec4_texels(wa.span), vec4_texels(wb.span), wo.span}, p,
                 s.groups_for(k, n));
    else
      s.dispatch(k, {wa.span, wb.span, wo.span}, p, s.groups_for(k, n));
  });
  return out;
}

}  // namespace

Tensor add(const Tensor& a, const Tensor& b) { return binary("add", "add", a, b); }
Tensor sub(const Tensor& a, const Tensor& b) { return binary("sub", "sub", a, b); }
Tensor mul(const Tensor& a, const Tensor& b) { return binary("mul", "mul", a, b); }

Tensor affine(const Tensor& x, float scale_by, float shift) {
  require_f32(x, "affine", "x");
  check_u32(x, "affine");
  gpu::Device& dev = device_of(x);
  Tensor out(dev, x.shape());
  const uint32_t lanes = vec4_ready({&x, &out}) ? 4 : 1;
  gpu::Kernel& k = dev.kernels().get(lanes == 4 ? "elementwise/affine_vec4" : "elementwise/affine");
  gpu::Stream& s = dev.stream();
  for_each_chunk(uint64_t(x.numel()), chunk_elements(dev), [&](uint64_t first, uint64_t count) {
    Window wx = window(x, first, count), wo = window(out, first, count);
    const uint32_t n = uint32_t(count / lanes);
    const AffinePush p{n, wx.offset / lanes, wo.offset / lanes, scale_by, shift};
    if (lanes == 4 && texel_views_ok({wx.span}, 16))
      s.dispatch(dev.kernels().get("elementwise/affine_vec4_texel"), {vec4_texels(wx.span), wo.span}, p, s.groups_for(k, n));
    else
      s.dispatch(k, {wx.span, wo.span}, p, s.groups_for(k, n));
  });
  return out;
}
Tensor scale(const Tensor& x, float s) { return affine(x, s, 0.0f); }
Tensor add_scalar(const Tensor& x, float s) { return affine(x, 1.0f, s); }

void fill(const Tensor& t, float value) {
  require_f32(t, "fill", "t");
  if (t.numel()) device_of(t).stream().fill(t.span(), std::bit_cast<uint32_t>(value));
}

Tensor full_like(const Tensor& t, float value) {
  require_f32(t, "full_like", "t");
  Tensor out(device_of(t), t.shape());
  fill(out, value);
  return out;
}

Tensor sum_per_channel(const Tensor& x) {
  require_f32(x, "sum_per_channel", "x");
  return channel_reduce(ChannelSum::Sum, x, {}, {}, 1.0f, "sum_per_channel");
}

Tensor mean_per_channel(const Tensor& x) {
  require_f32(x, "mean_per_channel", "x");
  NCInner d = nc_inner(x, "mean_per_channel");
  uint64_t count = d.n * d.inner;
  return channel_reduce(ChannelSum::Sum, x, {}, {}, count ? float(1.0 / double(count)) : NAN, "mean_per_channel");
}

namespace {
// The gradient of a per-channel operand: sum over everything but the channel, in b's shape.
Tensor reduce_to(const Tensor& g, const Shape& b_shape) {
  if (g.shape() == b_shape) return g;
  return sum_per_channel(g).reshape(b_shape);
}

// value (a 1-element or per-channel [C] tensor) broadcast to `shape` and scaled.
Tensor broadcast(const Tensor& value, const Shape& shape, bool per_channel, float scale_by, const char* op) {
  require_f32(value, op, "grad_out");
  Shape flat = per_channel ? shape : Shape{1, 1, shape_numel(shape)};
  if (!per_channel && value.numel() != 1)
    fail(op, "grad_out " + shape_string(value.shape()) + " must hold one value");
  Tensor zeros(device_of(value), flat);
  fill(zeros, 0.0f);
  // zeros + value keeps value's bits exactly (x + 0 = x, and -0 + 0 only flips the zero's sign).
  Tensor v = per_channel ? value : value.reshape({1});
  Tensor out = add(zeros, v).reshape(shape);
  return scale_by == 1.0f ? out : scale(out, scale_by);
}
}  // namespace

BinaryGrads add_backward(const Tensor& grad_out, const Shape& b_shape) {
  require_f32(grad_out, "add_backward", "grad_out");
  return {grad_out, reduce_to(grad_out, b_shape)};
}

BinaryGrads sub_backward(const Tensor& grad_out, const Shape& b_shape) {
  require_f32(grad_out, "sub_backward", "grad_out");
  return {grad_out, scale(reduce_to(grad_out, b_shape), -1.0f)};
}

BinaryGrads mul_backward(const Tensor& grad_out, const Tensor& a, const Tensor& b) {
  require_f32(grad_out, "mul_backward", "grad_out");
  require_same_shape(grad_out, a, "mul_backward", "grad_out", "a");
  return {mul(grad_out, b), reduce_to(mul(grad_out, a), b.shape())};
}

Tensor sum_backward(const Tensor& grad_out, const Shape& input_shape) {
  return broadcast(grad_out, input_shape, false, 1.0f, "sum_backward");
}

Tensor mean_backward(const Tensor& grad_out, const Shape& input_shape) {
  int64_t n = shape_numel(input_shape);
  return broadcast(grad_out, input_shape, false, n ? float(1.0 / double(n)) : 0.0f, "mean_backward");
}

Tensor sum_per_channel_backward(const Tensor& grad_out, const Shape& input_shape) {
  return broadcast(grad_out, input_shape, true, 1.0f, "sum_per_channel_backward");
}

Tensor mean_per_channel_backward(const Tensor& grad_out, const Shape& input_shape) {
  int64_t per = input_shape.size() >= 2 && input_shape[1] ? shape_numel(input_shape) / input_shape[1] : 0;
  return broadcast(grad_out, input_shape, true, per ? float(1.0 / double(per)) : 0.0f, "mean_per_channel_backward");
}

namespace detail {
void set_chunk_elements_for_testing(uint64_t elements) { chunk_override() = elements; }
}  // namespace detail

}  // namespace heatnet::ops
