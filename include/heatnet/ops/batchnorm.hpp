#pragma once
// 2-D batch normalisation over [N, C, ...] float32 tensors, with PyTorch's semantics:
// training normalises with the batch mean and biased variance and updates the running
// statistics in place with the unbiased variance; inference uses the running statistics.
// weight and bias are [C] (undefined tensors mean 1 and 0, i.e. affine=false).
#include "heatnet/tensor/tensor.hpp"

namespace heatnet::ops {

struct BatchNormResult {
  Tensor output;
  Tensor saved_mean;    // [C] batch mean
  Tensor saved_invstd;  // [C] 1 / sqrt(biased batch variance + eps)
};

// running_mean and running_var ([C]) are updated in place:
// running = (1 - momentum) * running + momentum * batch (variance unbiased, N*HW / (N*HW - 1)).
// Undefined running tensors skip the update (track_running_stats=false).
BatchNormResult batch_norm_train(const Tensor& x, const Tensor& weight, const Tensor& bias,
                                 const Tensor& running_mean, const Tensor& running_var, float momentum = 0.1f,
                                 float eps = 1e-5f);

Tensor batch_norm_eval(const Tensor& x, const Tensor& weight, const Tensor& bias, const Tensor& running_mean,
                       const Tensor& running_var, float eps = 1e-5f);

struct BatchNormGrads {
  Tensor grad_input;
  Tensor grad_weight;  // [C]
  Tensor grad_bias;    // [C]
};

// Backward of batch_norm_train (batch statistics), from its saved mean and invstd.
BatchNormGrads batch_norm_backward(const Tensor& grad_out, const Tensor& x, const Tensor& weight,
                                   const Tensor& saved_mean, const Tensor& saved_invstd);

// Backward of batch_norm_eval (the running statistics are constants): dx = dy * w * invstd,
// dweight = sum(dy * (x - running_mean) * invstd), dbias = sum(dy).
BatchNormGrads batch_norm_eval_backward(const Tensor& grad_out, const Tensor& x, const Tensor& weight,
                                        const Tensor& running_mean, const Tensor& running_var, float eps = 1e-5f);

}  // namespace heatnet::ops
