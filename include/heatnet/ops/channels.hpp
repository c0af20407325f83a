#pragma once
// Concatenation and slicing along the channel dimension (dim 1) of [N, C, ...] float32
// tensors, and their gradients. These are plain buffer copies (one per sample and part).
#include <cstdint>
#include <vector>

#include "heatnet/tensor/tensor.hpp"

namespace heatnet::ops {

// All parts share every dimension but 1.
Tensor channel_concat(const std::vector<Tensor>& parts);
// Splits grad_out back into parts of `channels[i]` channels each.
std::vector<Tensor> channel_concat_backward(const Tensor& grad_out, const std::vector<int64_t>& channels);

// Channels [begin, end) of x, copied.
Tensor channel_slice(const Tensor& x, int64_t begin, int64_t end);
// Gradient of channel_slice: zeros of x's shape (`channels` in dim 1) with grad_out at [begin, begin + C).
Tensor channel_slice_backward(const Tensor& grad_out, int64_t channels, int64_t begin);

}  // namespace heatnet::ops
