#pragma once
// Confusion matrix over int32 label maps, accumulated on the device with integer atomics
// (exact and independent of order). Row = true label, column = prediction
// (bincount(K * label + pred)), as the evaluation protocol's calculate_ious.
#include <cstdint>

#include "heatnet/tensor/tensor.hpp"

namespace heatnet::ops {

// A new (K, K) i32 matrix. Pixels whose label is ignore_index, or whose label or prediction
// lies outside [0, K), are skipped.
Tensor confusion_matrix(const Tensor& predictions, const Tensor& labels, int64_t num_classes,
                        int32_t ignore_index = 255);
// Adds into an existing (K, K) i32 matrix (a whole split: one matrix, many batches).
void confusion_accumulate(const Tensor& matrix, const Tensor& predictions, const Tensor& labels,
                          int32_t ignore_index = 255);

}  // namespace heatnet::ops
