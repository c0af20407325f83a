#version 450
#extension GL_GOOGLE_include_directive : require
// y = (x - mean[c]) * scale[c] + bias[c] over one element chunk (scale = weight * invstd).
// VEC4: four floats of one channel a lane (hn_lanes.glsl).
#include "hn_index.glsl"
#include "hn_lanes.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer X { ELEM x[]; };
layout(std430, binding = 1) readonly buffer Mean { float mean[]; };
layout(std430, binding = 2) readonly buffer Scale { float scale[]; };
layout(std430, binding = 3) readonly buffer Bias { float bias[]; };
layout(std430, binding = 4) writeonly buffer Y { ELEM y[]; };
layout(push_constant) uniform Push { uint count, x_off, y_off, mean_off, bias_off, base, inner, channels; } pc;
void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  uint c = ((pc.base + i * LANES) / pc.inner) % pc.channels;
  y[pc.y_off + i] = (x[pc.x_off + i] - mean[pc.mean_off + c]) * scale[c] + bias[pc.bias_off + c];
}
