#include "heatnet/ops/softmax.hpp"

#include "launch.hpp"

namespace heatnet::ops {
namespace {

Tensor forward(const Tensor& x, const char* shader, const char* op) {
  detail::check_dtype(x, DType::F32, op, "input");
  auto lay = detail::channel_layout(x, op, "input");
  Tensor y(detail::device_of(x), x.shape());
  if (lay.C) detail::launch(x, shader, {x.span(), y.span()}, lay, lay.pixels);
  return y;
}

Tensor backward(const Tensor& g, const Tensor& y, const char* shader, const char* op) {
  detail::check_dtype(g, DType::F32, op, "grad_out");
  detail::check_dtype(y, DType::F32, op, "output");
  detail::check_same_shape(g, y, op, "grad_out", "output");
  auto lay = detail::channel_layout(y, op, "output");
  Tensor gx(detail::device_of(y), y.shape());
  if (lay.C) detail::launch(y, shader, {g.span(), y.span(), gx.span()}, lay, lay.pixels);
  return gx;
}

}  // namespace

Tensor softmax(const Tensor& x) { return forward(x, "softmax/softmax", "softmax"); }
Tensor log_softmax(const Tensor& x) { return forward(x, "softmax/log_softmax", "log_softmax"); }
Tensor softmax_backward(const Tensor& g, const Tensor& y) {
  return backward(g, y, "softmax/softmax_backward", "softmax_backward");
}
Tensor log_softmax_backward(const Tensor& g, const Tensor& y) {
  return backward(g, y, "softmax/log_softmax_backward", "log_softmax_backward");
}

}  // namespace heatnet::ops
