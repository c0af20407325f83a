#pragma once
// Deterministic float32 reductions: the same input gives the same bits on every run (a fixed
// tree over workgroups, never float atomics).
#include "heatnet/tensor/tensor.hpp"

namespace heatnet::ops {

// Over every element; the result has shape {1}. mean of an empty tensor is NaN (as PyTorch).
Tensor sum(const Tensor& x);
Tensor mean(const Tensor& x);
Tensor sum_squares(const Tensor& x);

// Over the first (batch) dimension: (N, ...) -> (...), summed in order n = 0, 1, ...
Tensor sum_batch(const Tensor& x);
Tensor mean_batch(const Tensor& x);
Tensor sum_squares_batch(const Tensor& x);

}  // namespace heatnet::ops
