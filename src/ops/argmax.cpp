#include "heatnet/ops/argmax.hpp"

#include "launch.hpp"

namespace heatnet::ops {

ArgmaxResult argmax_confidence(const Tensor& logits) {
  const char* op = "argmax_confidence";
  detail::check_dtype(logits, DType::F32, op, "logits");
  detail::check_rank(logits, 4, op, "logits");
  auto lay = detail::channel_layout(logits, op, "logits");
  detail::require(lay.C > 0, op, "logits have no channels");
  gpu::Device& dev = detail::device_of(logits);
  ArgmaxResult r{Tensor(dev, detail::pixel_shape(logits), DType::I32), Tensor(dev, detail::pixel_shape(logits))};
  detail::launch(logits, "argmax/argmax", {logits.span(), r.labels.span(), r.confidence.span()}, lay, lay.pixels);
  return r;
}

}  // namespace heatnet::ops
