#version 450
#extension GL_GOOGLE_include_directive : require
// backward_grid.comp for OUTS (8) consecutive output pixels of a row a lane (Wout % OUTS == 0,
// Win % 4 == 0), as forward_runs.comp: the grid through an rgba32f texel view, and a local run
// (corners columns x0 .. x0 + OUTS of rows y0 and y0 + 1, all inside) reads per channel its
// grad_out as OUTS / 4 vec4 texels and each input row as OUTS / 4 + 1 aligned vec4 texels
// instead of OUTS scalar and 4 OUTS corner loads. Each output sums over the channels in
// backward_grid.comp's order with its expressions, all corners inside: the same bits. The
// (OUTS x 2) gradients go out as OUTS / 2 vec4 stores. Other runs are listed for
// backward_grid_runs_rest.comp (llvmpipe runs an untaken branch masked: see forward_runs.comp).
#ifndef OUTS
#define OUTS 8
#endif
// Groups: (runs of a row / 64, Hout, N), so no lane divides by the image size.
layout(local_size_x = 64) in;
layout(rgba32f, binding = 0) readonly uniform imageBuffer gout4;  // grad_out, four floats a texel
layout(rgba32f, binding = 1) readonly uniform imageBuffer src4;   // the input, four floats a texel
layout(rgba32f, binding = 2) readonly uniform imageBuffer grid4;  // two grid points a texel
layout(std430, binding = 3) writeonly buffer Out { vec4 ggrid4[]; };  // two gradients a vec4
layout(std430, binding = 4) buffer Rest { uint rest_count; uint rest[]; };
#include "bilinear.glsl"
#include "run_rows.glsl"

void main() {
  uint qx = gl_GlobalInvocationID.x, y = gl_WorkGroupID.y, n = gl_WorkGroupID.z;
  if (qx >= pc.Wout / OUTS) return;
  uint hw = pc.Hout * pc.Wout, p = y * pc.Wout + OUTS * qx, g0 = (n * hw + p) / 2u;
  Bilinear b[OUTS];
  const bool local = load_run(g0, b);
  int x0 = b[0].cx, y0 = b[0].cy;
  if (local) {
    uint plane = pc.Hin * pc.Win, go0 = (n * pc.C * hw + p) / 4u;
    uint r = uint(x0) & 3u, row0 = (n * pc.C * plane + uint(y0) * pc.Win + uint(x0)) / 4u, row1 = row0 + pc.Win / 4u;
    float gix[OUTS], giy[OUTS];
    for (uint j = 0; j < OUTS; ++j) {
      gix[j] = 0.0;
      giy[j] = 0.0;
    }
    for (uint c = 0; c < pc.C; ++c) {
      uint o = c * (plane / 4u);
      float top[OUTS + 1], bot[OUTS + 1];
      run_rows(row0 + o, row1 + o, r, top, bot);
      float go[OUTS];
      for (uint m = 0; m < OUTS / 4u; ++m) {
        vec4 q = imageLoad(gout4, int(go0 + c * (hw / 4u) + m));
        for (uint e = 0; e < 4u; ++e) go[4u * m + e] = q[e];
      }
      for (uint j = 0; j < OUTS; ++j) add_grid_terms(b[j], top[j], top[j + 1u], bot[j], bot[j + 1u], go[j], gix[j], giy[j]);
    }
    const vec2 m = grid_scale();
    for (uint j = 0; j < OUTS; j += 2u)
      ggrid4[g0 + j / 2u] = vec4(gix[j] * m.x, giy[j] * m.y, gix[j + 1u] * m.x, giy[j + 1u] * m.y);
  } else {
    rest[atomicAdd(rest_count, 1u)] = (n * pc.Hout + y) * (pc.Wout / OUTS) + qx;
  }
}
