#include "heatnet/ops/argmax.hpp"

#include "launch.hpp"

namespace heatnet::ops {

ArgmaxResult argmax_confidence(const Tensor& logits) {
  const char* op = "argmax_confidence";
  detail::check_dtype(logits, DType::F32, op, "logits");
  detail::check_rank(logits, 4, op, "logits");
  detail::require(logits.dim(1) > 0, op, "logits have no channels");
  gpu::Device& dev = detail::device_of(logits);
  ArgmaxResult r{Tensor(dev, detail::pixel_shape(logits), DType::I32), Tensor(dev, detail::pixel_shape(logits))};
  detail::for_pieces(logits.dim(0), detail::batch_rows(op, {&logits}), [&](int64_t b, int64_t e) {
    Tensor xs = logits.slice_rows(b, e), ls = r.labels.slice_rows(b, e), ps = r.confidence.slice_rows(b, e);
    auto lay = detail::channel_layout(xs, op, "logits");
    detail::launch(logits, "argmax/argmax", {xs.span(), ls.span(), ps.span()}, lay, lay.pixels);
  });
  return r;
}

}  // namespace heatnet::ops
