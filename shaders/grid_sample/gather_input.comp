#version 450
#extension GL_GOOGLE_include_directive : require
// d/d input per (n, c, y, x): sum over the pixel's sorted (p, corner) list of weight * grad_out,
// the weight recomputed exactly as the forward pass did.
#include "hn_index.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer G { float gout[]; };
layout(std430, binding = 1) readonly buffer Grid { vec2 grid[]; };
layout(std430, binding = 2) readonly buffer Offset { uint offset[]; };
layout(std430, binding = 3) readonly buffer Keys { uint keys[]; };
layout(std430, binding = 4) writeonly buffer Out { float gin[]; };
#include "bilinear.glsl"
void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  uint plane = pc.Hin * pc.Win, hw = pc.Hout * pc.Wout;
  uint nc = i / plane, n = nc / pc.C, pix = i % plane;
  uint t = n * plane + pix;
  float acc = 0.0;
  for (uint e = offset[t]; e < offset[t + 1u]; ++e) {
    uint key = keys[e], p = key >> 2u, k = key & 3u;
    vec2 g = grid[n * hw + p];
    Bilinear b = bilinear(g.x, g.y);
    acc += b.w[k] * gout[nc * hw + p];
  }
  gin[i] = acc;
}
