#version 450
#extension GL_GOOGLE_include_directive : require
// backward_grid_runs.comp's runs that were not local (listed there), each OUTS outputs of a
// row: every output is backward_grid.comp's sum (its corners, selects where it reads zero
// outside: the same bits), through texel views. Each invocation takes every stride-th listed run.
#include "hn_index.glsl"
#ifndef OUTS
#define OUTS 8
#endif
layout(local_size_x = 64) in;
layout(r32f, binding = 0) readonly uniform imageBuffer gout;
layout(r32f, binding = 1) readonly uniform imageBuffer src;
layout(rgba32f, binding = 2) readonly uniform imageBuffer grid4;  // two grid points a texel
layout(std430, binding = 3) writeonly buffer Out { vec4 ggrid4[]; };  // two gradients a vec4
layout(std430, binding = 4) readonly buffer Rest { uint rest_count; uint rest[]; };
#include "bilinear.glsl"

void main() {
  uint stride = gl_NumWorkGroups.x * gl_NumWorkGroups.y * gl_WorkGroupSize.x;
  uint hw = pc.Hout * pc.Wout, plane = pc.Hin * pc.Win, runs_row = pc.Wout / OUTS;
  const vec2 m = grid_scale();
  for (uint l = hn_global_index(); l < rest_count; l += stride) {
    uint run = rest[l], row = run / runs_row, n = row / pc.Hout, p = (row - n * pc.Hout) * pc.Wout + (run % runs_row) * OUTS;
    uint g0 = (n * hw + p) / 2u;
    for (uint jq = 0; jq < OUTS / 2u; ++jq) {
      vec4 g2 = imageLoad(grid4, int(g0 + jq)), res;
      for (uint i = 0; i < 2u; ++i) {
        vec2 g = i != 0u ? g2.zw : g2.xy;
        Bilinear b = bilinear(g.x, g.y);
        uint off[4];
        bool inside[4];
        for (uint k = 0; k < 4u; ++k) {
          inside[k] = corner_inside(b, k, off[k]);
          off[k] = inside[k] ? off[k] : 0u;  // a valid texel; its value is used only inside
        }
        float gix = 0.0, giy = 0.0;
        for (uint c = 0; c < pc.C; ++c) {
          uint base = (n * pc.C + c) * plane;
          float go = imageLoad(gout, int((n * pc.C + c) * hw + p + 2u * jq + i)).x;
          float v0 = imageLoad(src, int(base + off[0])).x, v1 = imageLoad(src, int(base + off[1])).x;
          float v2 = imageLoad(src, int(base + off[2])).x, v3 = imageLoad(src, int(base + off[3])).x;
          v0 = inside[0] ? v0 : 0.0;
          v1 = inside[1] ? v1 : 0.0;
          v2 = inside[2] ? v2 : 0.0;
          v3 = inside[3] ? v3 : 0.0;
          add_grid_terms(b, v0, v1, v2, v3, go, gix, giy);
        }
        res[2u * i] = gix * m.x;
        res[2u * i + 1u] = giy * m.y;
      }
      ggrid4[g0 + jq] = res;
    }
  }
}
