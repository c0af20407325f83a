#version 450
#extension GL_GOOGLE_include_directive : require
// softmax (or with -DLOG log-softmax) over channels, one invocation per pixel.
#include "hn_index.glsl"
#include "hn_channels.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Src { float x[]; };
layout(std430, binding = 1) writeonly buffer Dst { float y[]; };
layout(push_constant) uniform Push { uint C; uint inner; uint pixels; } pc;
void main() {
  uint pix = hn_global_index();
  if (pix >= pc.pixels) return;
  uint base = hn_pixel_base(pix, pc.C, pc.inner);
  float m, s;
  hn_channel_max(x, base, pc.C, pc.inner, m);
  hn_channel_expsum(x, base, pc.C, pc.inner, m, s);
#ifdef LOG
  float shift = m + log(s);
  for (uint c = 0; c < pc.C; ++c) y[base + c * pc.inner] = x[base + c * pc.inner] - shift;
#else
  float inv = 1.0 / s;
  for (uint c = 0; c < pc.C; ++c) y[base + c * pc.inner] = exp(x[base + c * pc.inner] - m) * inv;
#endif
}
