#version 450
#extension GL_GOOGLE_include_directive : require
// Dropout2d over one element chunk: o = keep(plane) ? x * scale : 0 with plane = n*C + c.
// The keep bit is a counter-based hash of (seed, plane), so the backward pass (the same kernel
// applied to dy) reproduces the forward mask without storing it. Must match
// heatnet::ops::dropout2d_keeps() in include/heatnet/ops/dropout.hpp. VEC4: four floats of
// one plane a lane (hn_lanes.glsl).
#include "hn_index.glsl"
#include "hn_lanes.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer X { ELEM x[]; };
layout(std430, binding = 1) writeonly buffer O { ELEM o[]; };
layout(push_constant) uniform Push { uint count, x_off, o_off, base, inner, seed_lo, seed_hi, threshold; float scale; } pc;

uint pcg_hash(uint v) {
  uint state = v * 747796405u + 2891336453u;
  uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  return (word >> 22u) ^ word;
}

void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  uint plane = (pc.base + i * LANES) / pc.inner;
  uint h = pcg_hash(pcg_hash(pcg_hash(plane) ^ pc.seed_lo) ^ pc.seed_hi);
  bool keep = (h >> 8) >= pc.threshold;  // 24 uniform bits against round(p * 2^24)
  o[pc.o_off + i] = keep ? x[pc.x_off + i] * pc.scale : ELEM(0.0);
}
