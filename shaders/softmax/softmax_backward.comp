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
  // g_x = y (g - g.y). At the most probable channel k, y_k may be near 1 and g_k - g.y nearly
  // cancels, so that one uses the equal sum_{j != k} y_j (g_k - g_j) (as sum_j y_j = 1); the
  // other channels have y_i <= 1/2 and keep the direct form.
  uint k = 0;
  float ymax = y[base];
  for (uint c = 0; c < pc.C; ++c) {
    uint i = base + c * pc.inner;
    acc += g[i] * y[i];
    if (y[i] > ymax) { ymax = y[i]; k = c; }
  }
  float gk = g[base + k * pc.inner], rest = 0.0;
  for (uint c = 0; c < pc.C; ++c) {
    uint i = base + c * pc.inner;
    if (c != k) rest += y[i] * (gk - g[i]);
  }
  for (uint c = 0; c < pc.C; ++c) {
    uint i = base + c * pc.inner;
    gx[i] = c == k ? y[i] * rest : y[i] * (g[i] - acc);
  }
#endif
}
