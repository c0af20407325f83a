#pragma once
// Bilinear resize of NCHW float32 tensors, exactly as PyTorch's upsample_bilinear2d
// (F.interpolate(mode="bilinear")), with align_corners false or true. Backward is a gather.
#include <cstdint>

#include "heatnet/tensor/tensor.hpp"

namespace heatnet::ops {

// To an output size.
Tensor resize_bilinear(const Tensor& x, int64_t out_h, int64_t out_w, bool align_corners = false);
// By scale factors: output = floor(in * scale); with align_corners=false the given scale is
// used for the source mapping (1 / scale), as PyTorch does when recompute_scale_factor is unset.
Tensor resize_bilinear_scale(const Tensor& x, double scale_h, double scale_w, bool align_corners = false);

// Gradient to the input of shape `input_shape`; the scales must be those of the forward call
// (0 = derived from the sizes).
Tensor resize_bilinear_backward(const Tensor& grad_out, const Shape& input_shape, bool align_corners = false,
                                double scale_h = 0, double scale_w = 0);

}  // namespace heatnet::ops
