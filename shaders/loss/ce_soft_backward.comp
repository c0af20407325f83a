#version 450
#extension GL_GOOGLE_include_directive : require
// d(loss)/d(logits) for soft targets: g / pixels * (softmax * sum_c t_c - t).
#include "hn_index.glsl"
#include "hn_channels.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer X { float x[]; };
layout(std430, binding = 1) readonly buffer T { float t[]; };
layout(std430, binding = 2) readonly buffer G { float grad_loss[]; };
layout(std430, binding = 3) writeonly buffer Gx { float gx[]; };
layout(push_constant) uniform Push { uint C; uint inner; uint pixels; float inv_pixels; } pc;
void main() {
  uint pix = hn_global_index();
  if (pix >= pc.pixels) return;
  uint base = hn_pixel_base(pix, pc.C, pc.inner);
  float m, s, tsum = 0.0;
  hn_channel_max(x, base, pc.C, pc.inner, m);
  hn_channel_expsum(x, base, pc.C, pc.inner, m, s);
  for (uint c = 0; c < pc.C; ++c) tsum += t[base + c * pc.inner];
  float coef = grad_loss[0] * pc.inv_pixels, inv = 1.0 / s;
  for (uint c = 0; c < pc.C; ++c) {
    uint i = base + c * pc.inner;
    gx[i] = coef * (exp(x[i] - m) * inv * tsum - t[i]);
  }
}
