#version 450
#extension GL_GOOGLE_include_directive : require
// d(loss)/d(logits) for hard labels: g w / den * (softmax - onehot) on counted pixels, else 0.
#include "hn_index.glsl"
#include "hn_channels.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer X { float x[]; };
layout(std430, binding = 1) readonly buffer L { int labels[]; };
layout(std430, binding = 2) readonly buffer G { float grad_loss[]; };
layout(std430, binding = 3) readonly buffer D { float den[]; };
layout(std430, binding = 4) writeonly buffer Gx { float gx[]; };
#ifdef WEIGHTED
layout(std430, binding = 5) readonly buffer W { float w[]; };
#endif
layout(push_constant) uniform Push { uint C; uint inner; uint pixels; int ignore_index; uint mode; } pc;
void main() {
  uint pix = hn_global_index();
  if (pix >= pc.pixels) return;
  int label = labels[pix];
  bool counted = label != pc.ignore_index && label >= 0 && uint(label) < pc.C;
  uint base = hn_pixel_base(pix, pc.C, pc.inner);
  if (!counted) {
    for (uint c = 0; c < pc.C; ++c) gx[base + c * pc.inner] = 0.0;
    return;
  }
  float weight = 1.0;
#ifdef WEIGHTED
  weight = w[pix];
#endif
  float coef = grad_loss[0] * weight / den[0];
  float m, s;
  hn_channel_max(x, base, pc.C, pc.inner, m);
  hn_channel_expsum(x, base, pc.C, pc.inner, m, s);
  float inv = 1.0 / s;
  for (uint c = 0; c < pc.C; ++c) {
    uint i = base + c * pc.inner;
    float p = exp(x[i] - m) * inv;
    gx[i] = coef * (p - (c == uint(label) ? 1.0 : 0.0));
  }
}
