#pragma once
// Softmax and log-softmax over the channel dimension (dim 1) of an (N, C, ...) float32 tensor,
// as torch.softmax(x, 1) / torch.log_softmax(x, 1): the channel maximum is subtracted first.
#include "heatnet/tensor/tensor.hpp"

namespace heatnet::ops {

Tensor softmax(const Tensor& x);
Tensor log_softmax(const Tensor& x);

// Gradients to x given the forward output y and the upstream gradient g:
//   softmax:      g_x = y * (g - sum_c g * y)
//   log_softmax:  g_x = g - exp(y) * sum_c g
Tensor softmax_backward(const Tensor& grad_out, const Tensor& y);
Tensor log_softmax_backward(const Tensor& grad_out, const Tensor& y);

}  // namespace heatnet::ops
