#version 450
#extension GL_GOOGLE_include_directive : require
// Soft-target cross entropy per pixel: -sum_c t_c (x_c - lse).
#include "hn_index.glsl"
#include "hn_channels.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer X { float x[]; };
layout(std430, binding = 1) readonly buffer T { float t[]; };
layout(std430, binding = 2) writeonly buffer Num { float num[]; };
layout(push_constant) uniform Push { uint C; uint inner; uint pixels; } pc;
void main() {
  uint pix = hn_global_index();
  if (pix >= pc.pixels) return;
  uint base = hn_pixel_base(pix, pc.C, pc.inner);
  float m, s;
  hn_channel_max(x, base, pc.C, pc.inner, m);
  hn_channel_expsum(x, base, pc.C, pc.inner, m, s);
  float lse = m + log(s), acc = 0.0;
  for (uint c = 0; c < pc.C; ++c) acc += t[base + c * pc.inner] * (lse - x[base + c * pc.inner]);
  num[pix] = acc;
}
