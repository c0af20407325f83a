#include "heatnet/ops/confusion.hpp"

#include "launch.hpp"

namespace heatnet::ops {
namespace {
struct Push {
  uint32_t count, K;
  int32_t ignore_index;
};
}  // namespace

void confusion_accumulate(const Tensor& matrix, const Tensor& predictions, const Tensor& labels, int32_t ignore_index) {
  const char* op = "confusion_accumulate";
  detail::check_dtype(matrix, DType::I32, op, "matrix");
  detail::check_dtype(predictions, DType::I32, op, "predictions");
  detail::check_dtype(labels, DType::I32, op, "labels");
  detail::check_same_shape(predictions, labels, op, "predictions", "labels");
  detail::require(matrix.rank() == 2 && matrix.dim(0) == matrix.dim(1) && matrix.dim(0) > 0, op,
                  "matrix must be (K, K), got " + shape_string(matrix.shape()));
  detail::for_pieces(labels.numel(), detail::chunk_elements(labels), [&](int64_t b, int64_t e) {
    Tensor ps = detail::flat_range(predictions, b, e), ls = detail::flat_range(labels, b, e);
    Push push{detail::u32(e - b), detail::u32(matrix.dim(0)), ignore_index};
    detail::launch(labels, "confusion/accumulate", {ps.span(), ls.span(), matrix.span()}, push, uint64_t(e - b));
  });
}

Tensor confusion_matrix(const Tensor& predictions, const Tensor& labels, int64_t num_classes, int32_t ignore_index) {
  detail::require(num_classes > 0, "confusion_matrix", "num_classes must be positive");
  detail::check_dtype(labels, DType::I32, "confusion_matrix", "labels");
  Tensor m(detail::device_of(labels), {num_classes, num_classes}, DType::I32);
  detail::stream_of(labels).fill(m.span(), 0);
  confusion_accumulate(m, predictions, labels, ignore_index);
  return m;
}

}  // namespace heatnet::ops
