#pragma once
// Losses with their gradients, float32, matching torch.nn.functional. Each loss is a {1}
// tensor; each backward takes the upstream gradient of that loss as a {1} tensor (so nothing
// waits for the host) and returns the gradient to its first input.
#include <cstdint>

#include "heatnet/tensor/tensor.hpp"

namespace heatnet::ops {

// The denominator of the mean in cross_entropy. With per-pixel loss l_i, weight w_i (1 when no
// weights are given) and v_i = 1 for counted pixels (label != ignore_index):
//   Weights: sum(v w l) / sum(v w)  F.cross_entropy(reduction='mean') (class-weighted form;
//            without weights: the mean over counted pixels)
//   Counted: sum(v w l) / sum(v)    (F.cross_entropy(..., reduction='none') * w)[v].mean()
//   All:     sum(v w l) / N*H*W     (F.cross_entropy(..., reduction='none') * w).mean(), the
//            authors' confidence-weighted night loss
// A zero denominator gives NaN, as in PyTorch. Labels outside [0, C) that are not the ignore
// index are not counted (PyTorch raises an error; a kernel cannot).
enum class CeNormalize : uint8_t { Weights, Counted, All };

struct CrossEntropyOptions {
  int32_t ignore_index = 255;
  CeNormalize normalize = CeNormalize::Weights;
};

// logits (N, C, H, W) f32, labels (N, H, W) i32, optional weights (N, H, W) f32.
Tensor cross_entropy(const Tensor& logits, const Tensor& labels, const CrossEntropyOptions& options = {},
                     const Tensor& weights = {});
Tensor cross_entropy_backward(const Tensor& grad_loss, const Tensor& logits, const Tensor& labels,
                              const CrossEntropyOptions& options = {}, const Tensor& weights = {});

// Soft targets (N, C, H, W) (probabilities per channel), as F.cross_entropy with a float
// target: mean over N*H*W of -sum_c t_c log_softmax(x)_c.
Tensor cross_entropy_soft(const Tensor& logits, const Tensor& targets);
Tensor cross_entropy_soft_backward(const Tensor& grad_loss, const Tensor& logits, const Tensor& targets);

// F.mse_loss(a, b) = mean((a - b)^2), b a tensor of a's shape or a constant (the LSGAN loss).
// The gradient to b is the negative of the gradient to a.
Tensor mse(const Tensor& a, const Tensor& b);
Tensor mse(const Tensor& a, float target);
Tensor mse_backward(const Tensor& grad_loss, const Tensor& a, const Tensor& b);
Tensor mse_backward(const Tensor& grad_loss, const Tensor& a, float target);

}  // namespace heatnet::ops
