#pragma once
// Differentiable network operations on Vars: elementwise arithmetic, activations, batch norm,
// pooling, resizing, channel concat/slice and dropout (the ops layer recorded on the tape).
#include <cstdint>
#include <vector>

#include "heatnet/autograd/var.hpp"
#include "heatnet/ops/conv2d.hpp"
#include "heatnet/ops/pooling.hpp"

namespace heatnet::autograd {

// bias may be an undefined Var (no bias).
Var conv2d(const Var& x, const Var& weight, const Var& bias, const ops::Conv2dParams& params);

// b may be a per-channel [C] or [1, C, 1, 1] operand; its gradient is reduced to its shape.
Var add(const Var& a, const Var& b);
Var sub(const Var& a, const Var& b);
Var mul(const Var& a, const Var& b);
Var scale(const Var& x, float s);
Var sum(const Var& x);   // {1}
Var mean(const Var& x);  // {1}

Var relu(const Var& x);
Var leaky_relu(const Var& x, float negative_slope);
Var prelu(const Var& x, const Var& weight);

// Training: batch statistics, running_mean/var updated in place (momentum, unbiased variance).
// Inference: the running statistics. weight/bias may be undefined Vars (affine = false).
Var batch_norm(const Var& x, const Var& weight, const Var& bias, const Tensor& running_mean,
               const Tensor& running_var, bool training, float momentum = 0.1f, float eps = 1e-5f);

Var max_pool2d(const Var& x, const ops::Pool2d& p);
Var adaptive_avg_pool2d(const Var& x, int64_t out_h, int64_t out_w);
Var resize_bilinear(const Var& x, int64_t out_h, int64_t out_w, bool align_corners = false);
Var channel_concat(const std::vector<Var>& parts);
Var channel_slice(const Var& x, int64_t begin, int64_t end);
// Channel-wise dropout; identity (no node) when not training or p == 0.
Var dropout2d(const Var& x, float p, uint64_t seed, bool training);

}  // namespace heatnet::autograd
