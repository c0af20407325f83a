#version 450
#extension GL_GOOGLE_include_directive : require
// forward.comp for OUTS (4 or 8) consecutive output pixels a lane (Wout % OUTS == 0, Win % 4 ==
// 0): the grid through an rgba32f texel view (two points a load) and the input through texel
// views (llvmpipe inlines imageLoad, while it loads per-lane storage-buffer values lane by
// lane), a vec4 store per four outputs and channel. A local run, whose corners are columns
// x0 .. x0 + OUTS of rows y0 and y0 + 1, all inside (a near-identity warp), reads each row from
// OUTS / 4 + 1 aligned vec4 texels instead of 2 OUTS scalar loads. Each output adds its
// in-bounds corners in forward.comp's order (a select where forward.comp branches), so the
// bits are forward.comp's.
#ifndef OUTS
#define OUTS 4
#endif
// Groups: (runs of a row / 64, Hout, N), so no lane divides by the image size.
layout(local_size_x = 64) in;
layout(r32f, binding = 0) readonly uniform imageBuffer src;
layout(rgba32f, binding = 1) readonly uniform imageBuffer grid4;  // two grid points a texel
layout(std430, binding = 2) writeonly buffer Out { vec4 dst4[]; };
layout(rgba32f, binding = 3) readonly uniform imageBuffer src4;  // the same input, four floats a texel
// Runs that are not local, for forward_runs_rest.comp (llvmpipe runs a branch no lane of a SIMD
// row takes, masked, and a loop at least once: the other runs' path in this kernel had cost as
// much as the local one).
layout(std430, binding = 4) buffer Rest { uint rest_count; uint rest[]; };
#include "bilinear.glsl"
#include "run_rows.glsl"

void main() {
  uint qx = gl_GlobalInvocationID.x, y = gl_WorkGroupID.y, n = gl_WorkGroupID.z;
  if (qx >= pc.Wout / OUTS) return;
  uint hw = pc.Hout * pc.Wout, p = y * pc.Wout + OUTS * qx, g0 = (n * hw + p) / 2u;
  Bilinear b[OUTS];
  const bool local = load_run(g0, b);
  uint plane = pc.Hin * pc.Win, out0 = (n * pc.C * hw + p) / 4u;
  int x0 = b[0].cx, y0 = b[0].cy;
  if (local) {
    uint r = uint(x0) & 3u, row0 = (n * pc.C * plane + uint(y0) * pc.Win + uint(x0)) / 4u, row1 = row0 + pc.Win / 4u;
    for (uint c = 0; c < pc.C; ++c) {
      uint o = c * (plane / 4u);
      float top[OUTS + 1], bot[OUTS + 1];
      run_rows(row0 + o, row1 + o, r, top, bot);
      for (uint j = 0; j < OUTS; j += 4u) {
        vec4 acc;
        for (uint e = 0; e < 4u; ++e) {
          Bilinear w = b[j + e];
          acc[e] = 0.0 + top[j + e] * w.w[0] + top[j + e + 1u] * w.w[1] + bot[j + e] * w.w[2] + bot[j + e + 1u] * w.w[3];
        }
        dst4[out0 + c * (hw / 4u) + j / 4u] = acc;
      }
    }
  } else {
    rest[atomicAdd(rest_count, 1u)] = (n * pc.Hout + y) * (pc.Wout / OUTS) + qx;
  }
}
