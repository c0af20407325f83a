#pragma once
// 2-D max pooling and adaptive average pooling on NCHW float32 tensors, PyTorch semantics.
// Backward passes are gathers (deterministic, no atomics).
#include <cstdint>

#include "heatnet/tensor/tensor.hpp"

namespace heatnet::ops {

// Max-pool geometry; the output size is PyTorch's floor mode (ceil_mode=false):
// out = floor((in + 2 * pad - dilation * (kernel - 1) - 1) / stride) + 1.
struct Pool2d {
  int64_t kernel_h = 1, kernel_w = 1;
  int64_t stride_h = 1, stride_w = 1;
  int64_t pad_h = 0, pad_w = 0;
  int64_t dilation_h = 1, dilation_w = 1;
  static Pool2d square(int64_t kernel, int64_t stride, int64_t pad = 0, int64_t dilation = 1) {
    return {kernel, kernel, stride, stride, pad, pad, dilation, dilation};
  }
};

// The output shape for input shape `in` (throws on invalid geometry).
Shape max_pool2d_output_shape(const Shape& in, const Pool2d& p);

struct MaxPoolResult {
  Tensor output;
  Tensor indices;  // i32, output's shape: the argmax as h * W + w within its input plane
};
// Padding acts as -inf; ties keep the first maximum in window order, NaN wins (PyTorch CPU).
MaxPoolResult max_pool2d(const Tensor& x, const Pool2d& p);
// Routes each output gradient to its argmax; `input_shape` is the forward input's shape.
Tensor max_pool2d_backward(const Tensor& grad_out, const Tensor& indices, const Shape& input_shape,
                           const Pool2d& p);

// Output bin (i, j) averages rows [floor(i*H/OH), ceil((i+1)*H/OH)) and the same for columns.
Tensor adaptive_avg_pool2d(const Tensor& x, int64_t out_h, int64_t out_w);
Tensor adaptive_avg_pool2d_backward(const Tensor& grad_out, const Shape& input_shape);

}  // namespace heatnet::ops
