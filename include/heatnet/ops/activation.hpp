#pragma once
// ReLU, LeakyReLU and PReLU on float32 tensors, forward and backward (PyTorch semantics:
// the derivative at 0 is taken from the negative side). Backward ops take the forward input.
#include "heatnet/tensor/tensor.hpp"

namespace heatnet::ops {

Tensor relu(const Tensor& x);
Tensor relu_backward(const Tensor& grad_out, const Tensor& x);

Tensor leaky_relu(const Tensor& x, float negative_slope = 0.01f);
Tensor leaky_relu_backward(const Tensor& grad_out, const Tensor& x, float negative_slope = 0.01f);

// PReLU: weight is [1] (one shared slope) or [C] (per channel of an [N, C, ...] input).
Tensor prelu(const Tensor& x, const Tensor& weight);
struct PReluGrads {
  Tensor grad_input;
  Tensor grad_weight;  // weight's shape
};
PReluGrads prelu_backward(const Tensor& grad_out, const Tensor& x, const Tensor& weight);

}  // namespace heatnet::ops
