#version 450
#extension GL_GOOGLE_include_directive : require
// Gradient of softmax (or with -DLOG log-softmax) from its output y, one invocation per pixel.
#include "hn_index.glsl"
#include "hn_channels.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer G { float g[]; };
layout(std430, binding = 1) readonly buffer Y { float y[]; };
layout(std430, binding = 2) writeonly buffer Dst { float gx[]; };
layout(push_constant) uniform Push { uint C; uint inner; uint pixels; } pc;
void main() {
  uint pix = hn_global_index();
  if (pix >= pc.pixels) return;
  uint base = hn_pixel_base(pix, pc.C, pc.inner);
  float acc = 0.0;
#ifdef LOG
  for (uint c = 0; c < pc.C; ++c) acc += g[base + c * pc.inner];
  for (uint c = 0; c < pc.C; ++c) {
    uint i = base + c * pc.inner;
    gx[i] = g[i] - exp(y[i]) * acc;
  }
#else
  if (pc.C <= 32u) {
    // y_i sum_j y_j (g_i - g_j): equal to y_i (g_i - sum_j g_j y_j) since sum_j y_j = 1, but
    // without the cancellation that formula suffers at a confident channel (y_i near 1).
    for (uint c = 0; c < pc.C; ++c) {
      uint i = base + c * pc.inner;
      float gi = g[i], s = 0.0;
      for (uint j = 0; j < pc.C; ++j) s += y[base + j * pc.inner] * (gi - g[base + j * pc.inner]);
      gx[i] = y[i] * s;
    }
    return;
  }
  for (uint c = 0; c < pc.C; ++c) acc += g[base + c * pc.inner] * y[base + c * pc.inner];
  for (uint c = 0; c < pc.C; ++c) {
    uint i = base + c * pc.inner;
    gx[i] = y[i] * (g[i] - acc);
  }
#endif
}
