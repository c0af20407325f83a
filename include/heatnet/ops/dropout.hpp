#pragma once
// Dropout2d (channel-wise dropout) on [N, C, ...] float32 tensors: in training each (n, c)
// plane is zeroed with probability p and the rest scaled by 1 / (1 - p); eval is the
// identity. The mask comes from a counter-based hash of (seed, n*C + c), so the backward pass
// regenerates it from the same seed instead of storing it.
#include <cstdint>

#include "heatnet/tensor/tensor.hpp"

namespace heatnet::ops {

Tensor dropout2d(const Tensor& x, float p, uint64_t seed, bool training = true);
// Gradient of a training-mode dropout2d(x, p, seed): dy with the same mask and scale.
Tensor dropout2d_backward(const Tensor& grad_out, float p, uint64_t seed);

// The host mirror of the shader's keep decision for plane n*C + c (shaders/dropout/dropout2d.comp).
inline uint32_t dropout_pcg_hash(uint32_t v) {
  uint32_t state = v * 747796405u + 2891336453u;
  uint32_t word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  return (word >> 22u) ^ word;
}
inline uint32_t dropout_threshold(float p) {
  // 24 uniform bits are compared against round(p * 2^24): keep probability 1 - p.
  double t = double(p) * 16777216.0 + 0.5;
  return t >= 16777216.0 ? 16777216u : uint32_t(t);
}
inline bool dropout2d_keeps(uint64_t seed, uint64_t plane, float p) {
  uint32_t h = dropout_pcg_hash(dropout_pcg_hash(dropout_pcg_hash(uint32_t(plane)) ^ uint32_t(seed)) ^
                                uint32_t(seed >> 32));
  return (h >> 8) >= dropout_threshold(p);
}

}  // namespace heatnet::ops
