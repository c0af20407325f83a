#pragma once
// Per-channel reductions over [N, C, ...] tensors, shared by the elementwise sums, batch norm
// and PReLU: 256 interleaved strand sums per (n, c) plane, over chunks of planes so no binding
// exceeds the storage range, folded per plane in a fixed tree, then joined over n in order.
#include "heatnet/tensor/tensor.hpp"

namespace heatnet::ops::detail {

enum class ChannelSum {
  Sum,        // x
  SqDev,      // (x - mean[c])^2
  DotDev,     // dy * (x - mean[c])
  PreluGrad,  // x > 0 ? 0 : x * dy
};

// scale * sum over n and space of the summand, as a [C] tensor. `dy` and `mean` are needed
// by the kinds that use them (undefined otherwise).
Tensor channel_reduce(ChannelSum kind, const Tensor& x, const Tensor& dy, const Tensor& mean, float scale,
                      const char* op);

// Batch norm backward's sum of dy and sum of dy * (x - mean[c]) per channel, the bits of the two
// channel_reduce calls; on CPU devices with whole-vec4 planes from one read of dy.
struct ChannelSums {
  Tensor sum_dy, sum_dot;
};
ChannelSums channel_sum_and_dotdev(const Tensor& x, const Tensor& dy, const Tensor& mean, const char* op);

}  // namespace heatnet::ops::detail
