#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_int64 : require
// gather_local.comp's shift path streamed down a column of ROWS rows (C <= CMAX channels, the
// count a specialization constant so the unrolled channel loops end at C). gather_local keeps
// the candidates of all its rows (ROWS + 1 candidate rows of 9 grid points, weights and
// grad_out) across its channel loop, so its lanes take 2 rows and read and evaluate 1.5
// candidate rows an output row; here output row i needs only candidate rows i and i + 1, so a
// lane keeps two of them (row i + 1's weights and every channel's grad_out carried to the next
// row) and reads and evaluates 1 + 1 / ROWS candidate rows an output row. Every output adds the
// same four terms in the same order (above-left, above-right, below-left, below-right from 0):
// gather_local's bits. ROWS divides TILE, so a lane's rows share one window; windows of several
// displacements are listed for gather_local_rest.comp as there. Stores: one u64vec4 a row (8
// gradients). Groups: (runs / 64, H / ROWS rounded up, N).
layout(local_size_x = 64) in;
layout(rgba32f, binding = 0) readonly uniform imageBuffer gout4;  // four floats a texel
layout(rgba32f, binding = 1) readonly uniform imageBuffer grid4;  // two grid points a texel
layout(std430, binding = 2) readonly buffer Window { ivec4 window[]; };
layout(std430, binding = 3) writeonly buffer Out { u64vec4 gin8[]; };  // o even: W % 8 == 0
layout(std430, binding = 4) buffer Rest { uint far_flag; uint rest_count; uint rest[]; };  // runs for gather_local_rest.comp
layout(push_constant) uniform Push {
  uint N; uint C; uint Hin; uint Win; uint Hout; uint Wout; uint align_corners; uint count;
  uint tiles_x; uint tiles_y;
} pc;
layout(constant_id = 0) const uint kChannels = 1;  // pc.C, at most CMAX
#define HN_GRID_PUSH_DECLARED
#include "bilinear.glsl"
#define TILE 16u
#define CMAX 4
#ifndef ROWS
#define ROWS 16u  // rows a lane (dividing TILE)
#endif
#define PACK2(v) packUint2x32(floatBitsToUint(v))

// Texel i of a view, i clamped into it: the values of clamped texels are never added.
#define TEXEL(v, i) imageLoad(v, clamp(i, 0, imageSize(v) - 1))

// One candidate row: its 9 grid points' weights (left corners for pixel m, right ones for
// pixel m - 1; l* above, r* below the sample) and whether each corner is where the shift puts it.
struct Cands {
  float al[9], ar[9], bl[9], br[9];
  bool ok[9];
};

// Candidate row s of output rows qy .. : the samples of row qy - dy - 1 + s, columns a .. a + 8.
Cands candidates(int qy, int s, int a, int qx0, ivec4 win, int n, int H, int W, out int g0) {
  Cands k;
  int py = qy - win.z - 1 + s, row = clamp(py, 0, H - 1);
  int first = n * H * W + row * W + a, t0 = first >> 1;
  g0 = (n * int(kChannels) * H * W + row * W + a) >> 2;
  vec2 pts[10];  // points 2 t0 .. 2 t0 + 9: candidate m is point m + (first & 1)
  for (int m = 0; m < 5; ++m) {
    vec4 t = TEXEL(grid4, t0 + m);
    pts[2 * m] = t.xy;
    pts[2 * m + 1] = t.zw;
  }
  for (int m = 0; m < 9; ++m) {
    vec2 g = (first & 1) != 0 ? pts[m + 1] : pts[m];
    Bilinear b = bilinear(g.x, g.y);
    k.ok[m] = py == row && a + m >= 0 && a + m < W && b.cx == qx0 + m - 1 && b.cy == qy - 1 + s;
    k.al[m] = b.w[3];
    k.ar[m] = b.w[2];
    k.bl[m] = b.w[1];
    k.br[m] = b.w[0];
  }
  return k;
}

// grad_out of candidate row (texel g0 of channel c): its 9 candidate columns, a + m at position
// r + m of three aligned vec4s, picked by selects (not an index): by r & 2, then r & 1.
void candidate_values(int t0, uint r, out float gv[9]) {
  vec4 t0v = TEXEL(gout4, t0), t1v = TEXEL(gout4, t0 + 1), t2v = TEXEL(gout4, t0 + 2);
  float f[12] = float[12](t0v.x, t0v.y, t0v.z, t0v.w, t1v.x, t1v.y, t1v.z, t1v.w, t2v.x, t2v.y, t2v.z, t2v.w);
  float h[10];
  for (uint k = 0; k < 10u; ++k) h[k] = (r & 2u) != 0u ? f[k + 2u] : f[k];
  for (uint m = 0; m < 9u; ++m) gv[m] = (r & 1u) != 0u ? h[m + 1u] : h[m];
}

void main() {
  uint rx = gl_GlobalInvocationID.x, qy = ROWS * gl_GlobalInvocationID.y, n = gl_WorkGroupID.z;  // rows qy .. qy + ROWS - 1
  if (rx >= pc.Win / 8u || qy >= pc.Hin) return;
  int W = int(pc.Win), H = int(pc.Hin), hw = H * W, qx0 = 8 * int(rx);
  uint rows_here = min(ROWS, pc.Hin - qy);
  ivec4 win = window[(n * pc.tiles_y + qy / TILE) * pc.tiles_x + uint(qx0) / TILE];  // the lane's tile
  uint out0 = (n * kChannels * uint(hw) + qy * uint(W) + uint(qx0)) / 4u;
  if (win.x == win.y && win.z == win.w) {
    int a = qx0 - win.x - 1;  // the first candidate column
    uint r = uint(a) & 3u;
    int g0;
    Cands up = candidates(int(qy), 0, a, qx0, win, int(n), H, W, g0);  // candidate row i
    float gu[CMAX][9];
    for (uint c = 0; c < kChannels; ++c) candidate_values(g0 + int(c) * (hw / 4), r, gu[c]);
    for (uint i = 0; i < rows_here; ++i) {  // input row qy + i: samples above in candidate row i, below in i + 1
      Cands dn = candidates(int(qy), int(i) + 1, a, qx0, win, int(n), H, W, g0);
      for (uint c = 0; c < kChannels; ++c) {
        float gd[9];
        candidate_values(g0 + int(c) * (hw / 4), r, gd);
        vec4 acc[2];
        for (uint j = 0; j < 8u; ++j) {
          float v = 0.0;
          // ascending p: above-left (corner 3), above-right (2), below-left (1), below-right (0)
          v = up.ok[j] ? v + up.al[j] * gu[c][j] : v;
          v = up.ok[j + 1u] ? v + up.ar[j + 1u] * gu[c][j + 1u] : v;
          v = dn.ok[j] ? v + dn.bl[j] * gd[j] : v;
          v = dn.ok[j + 1u] ? v + dn.br[j + 1u] * gd[j + 1u] : v;
          acc[j / 4u][j & 3u] = v;
        }
        uint o = out0 + c * uint(hw / 4) + i * uint(W / 4);
        gin8[o / 2u] = u64vec4(PACK2(acc[0].xy), PACK2(acc[0].zw), PACK2(acc[1].xy), PACK2(acc[1].zw));
        gu[c] = gd;
      }
      up = dn;
    }
  } else {
    uint run = (n * pc.Hin + qy) * (pc.Win / 8u) + rx, at = atomicAdd(rest_count, rows_here);
    for (uint i = 0; i < rows_here; ++i) rest[at + i] = run + i * (pc.Win / 8u);
  }
}
