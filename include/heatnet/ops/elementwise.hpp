#pragma once
// Elementwise arithmetic and sums over float32 tensors. Binary ops take two tensors of the
// same shape, or an [N, C, ...] tensor and a per-channel [C] / [1, C, 1, 1] vector (the
// second operand broadcast over batch and space). Sums are deterministic tree reductions.
// Every op allocates its result and records on the input's device stream without syncing.
#include <cstdint>

#include "heatnet/tensor/tensor.hpp"

namespace heatnet::ops {

Tensor add(const Tensor& a, const Tensor& b);
Tensor sub(const Tensor& a, const Tensor& b);
Tensor mul(const Tensor& a, const Tensor& b);

Tensor scale(const Tensor& x, float s);       // x * s
Tensor add_scalar(const Tensor& x, float s);  // x + s
// Affine map x * s + t in one pass (scale and add_scalar are its special cases).
Tensor affine(const Tensor& x, float s, float t);

// Fills t's elements with `value` in place (records a buffer fill).
void fill(const Tensor& t, float value);
Tensor full_like(const Tensor& t, float value);

// Whole-tensor sum and mean are in reduce.hpp (results of shape {1}).
// Per-channel sum and mean of an [N, C, ...] tensor over all but dimension 1: shape [C].
Tensor sum_per_channel(const Tensor& x);
Tensor mean_per_channel(const Tensor& x);

// Gradients. A per-channel b gets the sum of its gradient over batch and space. add and sub
// return grad_out itself (shared storage) where the gradient is the identity. The gradient of
// scale(x, s) is scale(grad_out, s), of add_scalar the identity.
struct BinaryGrads {
  Tensor grad_a, grad_b;
};
BinaryGrads add_backward(const Tensor& grad_out, const Shape& b_shape);
BinaryGrads sub_backward(const Tensor& grad_out, const Shape& b_shape);
BinaryGrads mul_backward(const Tensor& grad_out, const Tensor& a, const Tensor& b);
// grad_out is the 0-d (or 1-element) gradient of sum/mean; the result has `input_shape`.
Tensor sum_backward(const Tensor& grad_out, const Shape& input_shape);
Tensor mean_backward(const Tensor& grad_out, const Shape& input_shape);
// grad_out is [C]; the result broadcasts it over batch and space of `input_shape`.
Tensor sum_per_channel_backward(const Tensor& grad_out, const Shape& input_shape);
Tensor mean_per_channel_backward(const Tensor& grad_out, const Shape& input_shape);

namespace detail {
// Test hook: cap the elements one binding window holds (0 restores the device limit) so
// tests reach the chunked paths with small tensors.
void set_chunk_elements_for_testing(uint64_t elements);
}  // namespace detail

}  // namespace heatnet::ops
