#version 450
#extension GL_GOOGLE_include_directive : require
// Hard-label cross entropy per pixel: num = v w (lse - x_label), den = the pixel's share of
// the mean's denominator (see CeNormalize in loss.hpp). Summed by the host afterwards.
#include "hn_index.glsl"
#include "hn_channels.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer X { float x[]; };
layout(std430, binding = 1) readonly buffer L { int labels[]; };
layout(std430, binding = 2) writeonly buffer Num { float num[]; };
layout(std430, binding = 3) writeonly buffer Den { float den[]; };
#ifdef WEIGHTED
layout(std430, binding = 4) readonly buffer W { float w[]; };
#endif
layout(push_constant) uniform Push { uint C; uint inner; uint pixels; int ignore_index; uint mode; } pc;
void main() {
  uint pix = hn_global_index();
  if (pix >= pc.pixels) return;
  int label = labels[pix];
  bool counted = label != pc.ignore_index && label >= 0 && uint(label) < pc.C;
  float weight = 1.0;
#ifdef WEIGHTED
  weight = w[pix];
#endif
  float d = pc.mode == 2 ? 1.0 : (counted ? (pc.mode == 0 ? weight : 1.0) : 0.0);
  float n = 0.0;
  if (counted) {
    uint base = hn_pixel_base(pix, pc.C, pc.inner);
    float m, s;
    hn_channel_max(x, base, pc.C, pc.inner, m);
    hn_channel_expsum(x, base, pc.C, pc.inner, m, s);
    n = weight * (m + log(s) - x[base + uint(label) * pc.inner]);
  }
  num[pix] = n;
  den[pix] = d;
}
