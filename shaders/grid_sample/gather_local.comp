#version 450
#extension GL_GOOGLE_include_directive : require
// The local input gradient (same-size grids, W % 8 == 0, where local_route.comp found every
// sample near its tile): one lane a run of 8 input pixels of a row, all channels. A pixel
// q's gradient sums weight * grad_out over the samples p with a corner at q, in ascending p
// (each p has at most one corner at q): the order of the sorted gather (gather_input.comp),
// so the same bits. Where the tile's window is one displacement (dx, dy) (a shift, the common
// warp), q's only candidates are the 2 x 2 samples at q - (dx, dy) - {0, 1}: the run reads
// the 9 candidate columns of its 2 candidate rows as aligned vec4 texels (grid points and
// grad_out) and checks each candidate's corner. Elsewhere (edge runs, windows of several
// displacements) each pixel loops over its window's samples. Groups: (runs / 64, H, N).
layout(local_size_x = 64) in;
layout(rgba32f, binding = 0) readonly uniform imageBuffer gout4;  // four floats a texel
layout(rgba32f, binding = 1) readonly uniform imageBuffer grid4;  // two grid points a texel
layout(std430, binding = 2) readonly buffer Window { ivec4 window[]; };
layout(std430, binding = 3) writeonly buffer Out { vec4 gin4[]; };
layout(push_constant) uniform Push {
  uint N; uint C; uint Hin; uint Win; uint Hout; uint Wout; uint align_corners; uint count;
  uint tiles_x; uint tiles_y;
} pc;
#define HN_GRID_PUSH_DECLARED
#include "bilinear.glsl"
#define TILE 16u

vec2 grid_point(uint i) {  // grid point i of the whole piece
  vec4 t = imageLoad(grid4, int(i >> 1u));
  return (i & 1u) != 0u ? t.zw : t.xy;
}

void main() {
  uint rx = gl_GlobalInvocationID.x, qy = gl_WorkGroupID.y, n = gl_WorkGroupID.z;
  if (rx >= pc.Win / 8u) return;
  uint W = pc.Win, H = pc.Hin, hw = H * W, qx0 = 8u * rx;
  ivec4 win = window[(n * pc.tiles_y + qy / TILE) * pc.tiles_x + qx0 / TILE];
  int a = int(qx0) - win.x - 1;  // the first candidate column of a one-displacement window
  uint out0 = (n * pc.C * hw + qy * W + qx0) / 4u;
  if (win.x == win.y && win.z == win.w && a >= 0 && a + 8 < int(W)) {
    int rows[2] = int[2](int(qy) - win.z - 1, int(qy) - win.z);  // samples above (corners 2, 3) and below (0, 1)
    float wl[2][9], wr[2][9];  // candidate m's weight for pixel m - 1 (its right corner) and for pixel m (left)
    bool okl[2][9];
    uint g0[2];
    for (uint s = 0; s < 2u; ++s) {
      int py = clamp(rows[s], 0, int(H) - 1);
      bool valid = rows[s] == py;
      uint first = n * hw + uint(py) * W + uint(a), t0 = first >> 1u;
      g0[s] = (n * pc.C * hw + uint(py) * W + uint(a)) >> 2u;
      vec2 pts[10];  // points 2 t0 .. 2 t0 + 9: candidate m is point m + (first & 1)
      for (uint m = 0; m < 5u; ++m) {
        vec4 t = imageLoad(grid4, int(t0 + m));
        pts[2u * m] = t.xy;
        pts[2u * m + 1u] = t.zw;
      }
      for (uint m = 0; m < 9u; ++m) {
        vec2 g = (first & 1u) != 0u ? pts[m + 1u] : pts[m];
        Bilinear b = bilinear(g.x, g.y);
        okl[s][m] = valid && b.cx == int(qx0 + m) - 1 && b.cy == int(qy) - 1 + int(s);
        wl[s][m] = b.w[s == 0u ? 3 : 1];  // corner (x0 + 1, .): pixel m - 1
        wr[s][m] = b.w[s == 0u ? 2 : 0];  // corner (x0, .): pixel m
      }
    }
    uint r = uint(a) & 3u;
    for (uint c = 0; c < pc.C; ++c) {
      float gv[2][9];
      for (uint s = 0; s < 2u; ++s) {
        uint t0 = g0[s] + c * (hw / 4u);
        vec4 t0v = imageLoad(gout4, int(t0)), t1v = imageLoad(gout4, int(t0 + 1u)), t2v = imageLoad(gout4, int(t0 + 2u));
        float f[12] = float[12](t0v.x, t0v.y, t0v.z, t0v.w, t1v.x, t1v.y, t1v.z, t1v.w, t2v.x, t2v.y, t2v.z, t2v.w);
        for (uint m = 0; m < 9u; ++m)  // float a + m: position r + m of the twelve loaded (selects, not an index)
          gv[s][m] = r == 0u ? f[m] : r == 1u ? f[m + 1u] : r == 2u ? f[m + 2u] : f[m + 3u];
      }
      vec4 acc[2] = vec4[2](vec4(0.0), vec4(0.0));
      for (uint j = 0; j < 8u; ++j) {
        float v = 0.0;
        // ascending p: above-left (corner 3), above-right (2), below-left (1), below-right (0)
        v = okl[0][j] ? v + wl[0][j] * gv[0][j] : v;
        v = okl[0][j + 1u] ? v + wr[0][j + 1u] * gv[0][j + 1u] : v;
        v = okl[1][j] ? v + wl[1][j] * gv[1][j] : v;
        v = okl[1][j + 1u] ? v + wr[1][j + 1u] * gv[1][j + 1u] : v;
        acc[j / 4u][j & 3u] = v;
      }
      gin4[out0 + c * (hw / 4u)] = acc[0];
      gin4[out0 + c * (hw / 4u) + 1u] = acc[1];
    }
    return;
  }
#ifndef FASTONLY
  for (uint c = 0; c < pc.C; ++c) {
    vec4 acc[2];
    for (uint j = 0; j < 8u; ++j) {
      int qx = int(qx0 + j);
      float v = 0.0;
      int ya = max(int(qy) - 1 - win.w, 0), yb = min(int(qy) - win.z, int(H) - 1);
      int xa = max(qx - 1 - win.y, 0), xb = min(qx - win.x, int(W) - 1);
      for (int py = ya; py <= yb; ++py)
        for (int px = xa; px <= xb; ++px) {
          uint p = uint(py) * W + uint(px);
          vec2 g = grid_point(n * hw + p);
          Bilinear b = bilinear(g.x, g.y);
          int kx = qx - b.cx, ky = int(qy) - b.cy;
          if (kx >= 0 && kx <= 1 && ky >= 0 && ky <= 1) {
            uint f = (n * pc.C + c) * hw + p;
            v += b.w[kx + 2 * ky] * imageLoad(gout4, int(f >> 2u))[f & 3u];
          }
        }
      acc[j / 4u][j & 3u] = v;
    }
    gin4[out0 + c * (hw / 4u)] = acc[0];
    gin4[out0 + c * (hw / 4u) + 1u] = acc[1];
  }
#endif
}
