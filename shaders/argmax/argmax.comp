#version 450
#extension GL_GOOGLE_include_directive : require
// First index of the channel maximum (strict > keeps the first on ties; a NaN counts as the
// maximum, as torch.argmax) and the max softmax probability.
#include "hn_index.glsl"
#include "hn_channels.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer X { float x[]; };
layout(std430, binding = 1) writeonly buffer L { int labels[]; };
layout(std430, binding = 2) writeonly buffer P { float conf[]; };
layout(push_constant) uniform Push { uint C; uint inner; uint pixels; } pc;
void main() {
  uint pix = hn_global_index();
  if (pix >= pc.pixels) return;
  uint base = hn_pixel_base(pix, pc.C, pc.inner);
  float m = x[base];
  int best = 0;
  for (uint c = 1; c < pc.C; ++c) {
    float v = x[base + c * pc.inner];
    if (!isnan(m) && (v > m || isnan(v))) { m = v; best = int(c); }
  }
  float s;
  hn_channel_expsum(x, base, pc.C, pc.inner, m, s);
  labels[pix] = best;
  conf[pix] = 1.0 / s;
}
