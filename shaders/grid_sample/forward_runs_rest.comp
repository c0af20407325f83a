#version 450
#extension GL_GOOGLE_include_directive : require
// forward_runs.comp's runs that were not local (listed there), each OUTS outputs of a row:
// every output adds its in-bounds corners in forward.comp's order (a select where forward.comp
// branches), so the bits are forward.comp's. Each invocation takes every stride-th listed run.
#include "hn_index.glsl"
#ifndef OUTS
#define OUTS 8
#endif
layout(local_size_x = 64) in;
layout(r32f, binding = 0) readonly uniform imageBuffer src;
layout(rgba32f, binding = 1) readonly uniform imageBuffer grid4;  // two grid points a texel
layout(std430, binding = 2) writeonly buffer Out { vec4 dst4[]; };
layout(std430, binding = 3) readonly buffer Rest { uint rest_count; uint rest[]; };
#include "bilinear.glsl"

void main() {
  uint stride = gl_NumWorkGroups.x * gl_NumWorkGroups.y * gl_WorkGroupSize.x;
  uint hw = pc.Hout * pc.Wout, plane = pc.Hin * pc.Win, runs_row = pc.Wout / OUTS;
  for (uint l = hn_global_index(); l < rest_count; l += stride) {
    uint run = rest[l], row = run / runs_row, n = row / pc.Hout, p = (row - n * pc.Hout) * pc.Wout + (run % runs_row) * OUTS;
    uint g0 = (n * hw + p) / 2u, out0 = (n * pc.C * hw + p) / 4u;
    for (uint c = 0; c < pc.C; ++c) {
      uint base = (n * pc.C + c) * plane;
      for (uint jq = 0; jq < OUTS / 4u; ++jq) {
        vec4 acc = vec4(0.0);
        for (uint i = 0; i < 4u; ++i) {
          vec4 t = imageLoad(grid4, int(g0 + 2u * jq + i / 2u));
          vec2 g = (i & 1u) != 0u ? t.zw : t.xy;
          Bilinear b = bilinear(g.x, g.y);
          for (uint k = 0; k < 4u; ++k) {
            uint off;
            bool inside = corner_inside(b, k, off);
            float v = imageLoad(src, int(base + (inside ? off : 0u))).x;  // a valid texel; added only inside
            acc[i] = inside ? acc[i] + v * b.w[k] : acc[i];
          }
        }
        dst4[out0 + c * (hw / 4u) + jq] = acc;
      }
    }
  }
}
