#include "heatnet/ops/softmax.hpp"

#include <string>

#include "launch.hpp"
#include "env_switch.hpp"
#include "texel_input.hpp"

namespace heatnet::ops {
namespace {

// Up to 16 channels the quad kernels keep the inputs (softmax: their exps) in registers between
// their channel passes (-DCMAX variants, the same bits): the variant's suffix, "" for the kernels
// that read them again. HEATNET_SOFTMAX_LEGACY=1 keeps the rereads (benchmarks, tests; read on
// every call so a test can compare both).
std::string cached_channels(uint32_t C) {
  return detail::env_switch("HEATNET_SOFTMAX_LEGACY") || C > 16 ? "" : C <= 12 ? "_c12" : "_c16";
}

// `shader` and its QUAD variant `quad` (four pixels a lane; the same bits).
Tensor forward(const Tensor& x, const char* shader, const char* quad, const char* op) {
  detail::check_dtype(x, DType::F32, op, "input");
  detail::channel_layout(x, op, "input");
  Tensor y(detail::device_of(x), x.shape());
  detail::for_pieces(x.dim(0), detail::batch_rows(op, {&x}), [&](int64_t b, int64_t e) {
    Tensor xs = x.slice_rows(b, e), ys = y.slice_rows(b, e);
    auto lay = detail::channel_layout(xs, op, "input");
    const std::string cached = lay.C ? cached_channels(lay.C) : "";
    // The register-kept quad kernels read x through a texel view where its window allows one.
    if (lay.C && detail::quad_pixels(lay) && !cached.empty() && detail::texel_views_ok({xs.span()}, 16))
      detail::launch_quads(x, (quad + cached + "_texel").c_str(), {detail::vec4_texels(xs.span()), ys.span()}, lay, lay);
    else if (lay.C && detail::quad_pixels(lay))
      detail::launch_quads(x, (quad + cached).c_str(), {xs.span(), ys.span()}, lay, lay);
    else if (lay.C)
      detail::launch(x, shader, {xs.span(), ys.span()}, lay, lay.pixels);
  });
  return y;
}

Tensor backward(const Tensor& g, const Tensor& y, const char* shader, const char* op) {
  detail::check_dtype(g, DType::F32, op, "grad_out");
  detail::check_dtype(y, DType::F32, op, "output");
  detail::check_same_shape(g, y, op, "grad_out", "output");
  detail::channel_layout(y, op, "output");
  Tensor gx(detail::device_of(y), y.shape());
  detail::for_pieces(y.dim(0), detail::batch_rows(op, {&y}), [&](int64_t b, int64_t e) {
    Tensor gs = g.slice_rows(b, e), ys = y.slice_rows(b, e), gxs = gx.slice_rows(b, e);
    auto lay = detail::channel_layout(ys, op, "output");
    if (lay.C) detail::launch(y, shader, {gs.span(), ys.span(), gxs.span()}, lay, lay.pixels);
  });
  return gx;
}

}  // namespace

Tensor softmax(const Tensor& x) { return forward(x, "softmax/softmax", "softmax/softmax_quad", "softmax"); }
Tensor log_softmax(const Tensor& x) {
  return forward(x, "softmax/log_softmax", "softmax/log_softmax_quad", "log_softmax");
}
Tensor softmax_backward(const Tensor& g, const Tensor& y) {
  return backward(g, y, "softmax/softmax_backward", "softmax_backward");
}
Tensor log_softmax_backward(const Tensor& g, const Tensor& y) {
  return backward(g, y, "softmax/log_softmax_backward", "log_softmax_backward");
}

}  // namespace heatnet::ops
