#pragma once
// Per-pixel argmax over the channels of (N, C, H, W) logits with the winning softmax
// probability: the teacher's hard label and its confidence (the per-pixel CE weight).
#include "heatnet/tensor/tensor.hpp"

namespace heatnet::ops {

struct ArgmaxResult {
  Tensor labels;      // (N, H, W) i32: the first channel holding the maximum (torch.argmax)
  Tensor confidence;  // (N, H, W) f32: softmax(x, 1).max(1), = 1 / sum_c exp(x_c - max)
};

ArgmaxResult argmax_confidence(const Tensor& logits);

}  // namespace heatnet::ops
