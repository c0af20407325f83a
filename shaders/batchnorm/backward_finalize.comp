#version 450
#extension GL_GOOGLE_include_directive : require
// Per channel, from sum(dy) and sum(dy * (x - mean)) over the batch (training-mode formula):
// dweight = sum(dy*(x-mean)) * invstd, dbias = sum(dy), and the coefficients of
// dx = k1 * (dy - mean_dy - (x - mean) * k2) with k1 = weight*invstd, k2 = invstd^2 * mean(dy*(x-mean)).
#include "hn_index.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer SumDy { float sum_dy[]; };
layout(std430, binding = 1) readonly buffer SumDot { float sum_dot[]; };
layout(std430, binding = 2) readonly buffer Invstd { float invstd[]; };
layout(std430, binding = 3) readonly buffer W { float w[]; };
layout(std430, binding = 4) writeonly buffer DW { float dw[]; };
layout(std430, binding = 5) writeonly buffer DB { float db[]; };
layout(std430, binding = 6) writeonly buffer Coef { vec4 coef[]; };
layout(push_constant) uniform Push { uint channels, invstd_off, w_off; float inv_count; } pc;
void main() {
  uint c = hn_global_index();
  if (c >= pc.channels) return;
  float is = invstd[pc.invstd_off + c];
  float sdy = sum_dy[c], sdot = sum_dot[c];
  dw[c] = sdot * is;
  db[c] = sdy;
  coef[c] = vec4(w[pc.w_off + c] * is, sdy * pc.inv_count, is * is * sdot * pc.inv_count, 0.0);
}
