#version 450
#extension GL_GOOGLE_include_directive : require
// d/d grid per (n, p), as PyTorch's grid_sampler_2d_backward: the sample's derivative in the
// source coordinates, summed over channels, times d(source)/d(grid).
#include "hn_index.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer G { float gout[]; };
layout(std430, binding = 1) readonly buffer In { float src[]; };
layout(std430, binding = 2) readonly buffer Grid { vec2 grid[]; };
layout(std430, binding = 3) writeonly buffer Out { vec2 ggrid[]; };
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
  float x1 = b.x0 + 1.0, y1 = b.y0 + 1.0;
  uint plane = pc.Hin * pc.Win;
  float gix = 0.0, giy = 0.0;
  for (uint c = 0; c < pc.C; ++c) {
    uint base = (n * pc.C + c) * plane;
    float go = gout[(n * pc.C + c) * hw + p];
    float v0 = inside[0] ? src[base + off[0]] : 0.0, v1 = inside[1] ? src[base + off[1]] : 0.0;
    float v2 = inside[2] ? src[base + off[2]] : 0.0, v3 = inside[3] ? src[base + off[3]] : 0.0;
    gix -= v0 * (y1 - b.iy) * go;
    giy -= v0 * (x1 - b.ix) * go;
    gix += v1 * (y1 - b.iy) * go;
    giy -= v1 * (b.ix - b.x0) * go;
    gix -= v2 * (b.iy - b.y0) * go;
    giy += v2 * (x1 - b.ix) * go;
    gix += v3 * (b.iy - b.y0) * go;
    giy += v3 * (b.ix - b.x0) * go;
  }
  float mx = pc.align_corners != 0u ? float(pc.Win - 1u) / 2.0 : float(pc.Win) / 2.0;
  float my = pc.align_corners != 0u ? float(pc.Hin - 1u) / 2.0 : float(pc.Hin) / 2.0;
  ggrid[i] = vec2(gix * mx, giy * my);
}
