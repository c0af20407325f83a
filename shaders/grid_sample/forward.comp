#version 450
#extension GL_GOOGLE_include_directive : require
// out[n, c, p] = sum of the in-bounds corners' weight * input, one invocation per (n, p).
#include "hn_index.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer In { float src[]; };
layout(std430, binding = 1) readonly buffer Grid { vec2 grid[]; };
layout(std430, binding = 2) writeonly buffer Out { float dst[]; };
#include "bilinear.glsl"
void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  uint hw = pc.Hout * pc.Wout, n = i / hw, p = i % hw;
  vec2 g = grid[i];
  Bilinear b = bilinear(g.x, g.y);
  uint off[4];
  bool inside[4];
  for (uint k = 0; k < 4u; ++k) inside[k] = corner_inside(b, k, off[k]);
  uint plane = pc.Hin * pc.Win;
  for (uint c = 0; c < pc.C; ++c) {
    uint base = (n * pc.C + c) * plane;
    float acc = 0.0;
    for (uint k = 0; k < 4u; ++k)
      if (inside[k]) acc += src[base + off[k]] * b.w[k];
    dst[(n * pc.C + c) * hw + p] = acc;
  }
}
