#pragma once
// 2-D convolution, float32, NCHW, forward and backward, as implicit GEMMs on the device's
// stream (recorded, never synchronised). Sizes follow PyTorch: x is N,C,H,W, w is K,C,R,S,
// y is N,K,P,Q with P = (H + 2*pad_h - dilation_h*(R-1) - 1) / stride_h + 1 (Q likewise).
#include <cstdint>

#include "heatnet/tensor/tensor.hpp"

namespace heatnet::ops {

struct Conv2dParams {
  int stride_h = 1, stride_w = 1, pad_h = 0, pad_w = 0, dilation_h = 1, dilation_w = 1;
};

// Which kernels run. Auto picks CpuDevice on a software rasteriser (lavapipe), Gpu otherwise.
enum class ConvPath {
  Auto,
  Reference,  // one output element per invocation, direct loops: the on-device oracle
  CpuDevice,  // register-blocked vec4 tiles, operands via uniform texel buffers, no shared memory
  Gpu,        // shared-memory block tiles with 4x4 thread tiles
};
const char* conv_path_name(ConvPath path);
ConvPath resolve_conv_path(ConvPath path, const gpu::Device& device);  // Auto -> the device's choice

// y = conv(x, w) + bias. `bias` may be null.
Tensor conv2d(const Tensor& x, const Tensor& w, const Tensor* bias, const Conv2dParams& params,
              ConvPath path = ConvPath::Auto);

struct Conv2dGrads {
  Tensor grad_input;   // N,C,H,W when asked for, else undefined
  Tensor grad_weight;  // K,C,R,S
  Tensor grad_bias;    // K
};
// Gradients of sum(grad_out * conv2d(x, w, b)). grad-weight and grad-bias are reduced in a
// fixed order (split-K partials, no float atomics): the same bits on every run.
Conv2dGrads conv2d_backward(const Tensor& grad_out, const Tensor& x, const Tensor& w, bool need_input,
                            bool need_weight, bool need_bias, const Conv2dParams& params,
                            ConvPath path = ConvPath::Auto);

// Output height or width: PyTorch's formula; throws InputError when it is below 1.
int64_t conv2d_out_size(int64_t in, int64_t kernel, int stride, int pad, int dilation);
// Multiply-adds * 2 of one pass (forward, grad-input and grad-weight each do this many).
double conv2d_flops(const Shape& x, const Shape& w, const Conv2dParams& params);

}  // namespace heatnet::ops
