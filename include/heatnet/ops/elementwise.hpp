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

// Whole-tensor sum and mean: 0-dimensional results (shape {}).
Tensor sum(const Tensor& x);
Tensor mean(const Tensor& x);
// Per-channel sum and mean of an [N, C, ...] tensor over all but dimension 1: shape [C].
Tensor sum_per_channel(const Tensor& x);
Tensor mean_per_channel(const Tensor& x);

// Gradients of the broadcasting forms reduce over the broadcast dimensions:
// for add(a, b) with b per-channel, grad_b = sum_per_channel(grad_out), etc.

namespace detail {
// Test hook: cap the elements one binding window holds (0 restores the device limit) so
// tests reach the chunked paths with small tensors.
void set_chunk_elements_for_testing(uint64_t elements);
}  // namespace detail

}  // namespace heatnet::ops
