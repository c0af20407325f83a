#version 450
#extension GL_GOOGLE_include_directive : require
// dx = k1 * (dy - mean_dy - (x - mean) * k2) per element chunk; coef[c] = (k1, mean_dy, k2, 0).
// VEC4: four floats of one channel a lane (hn_lanes.glsl).
#include "hn_index.glsl"
#include "hn_lanes.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer DY { ELEM dy[]; };
layout(std430, binding = 1) readonly buffer X { ELEM x[]; };
layout(std430, binding = 2) readonly buffer Mean { float mean[]; };
layout(std430, binding = 3) readonly buffer Coef { vec4 coef[]; };
layout(std430, binding = 4) writeonly buffer DX { ELEM dx[]; };
layout(push_constant) uniform Push { uint count, dy_off, x_off, dx_off, mean_off, base, inner, channels; } pc;
void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  uint c = ((pc.base + i * LANES) / pc.inner) % pc.channels;
  vec4 k = coef[c];
  dx[pc.dx_off + i] = k.x * (dy[pc.dy_off + i] - k.y - (x[pc.x_off + i] - mean[pc.mean_off + c]) * k.z);
}
