#version 450
#extension GL_GOOGLE_include_directive : require
#ifdef STORE64
#extension GL_ARB_gpu_shader_int64 : require
#endif
// The local input gradient (same-size grids, W % 8 == 0, where local_route.comp found every
// sample near its tile): one lane a run of 8 input pixels of two rows, all channels. A pixel
// q's gradient sums weight * grad_out over the samples p with a corner at q, in ascending p
// (each p has at most one corner at q): the order of the sorted gather (gather_input.comp),
// so the same bits. Where the tile's window is one displacement (dx, dy) (a shift, the common
// warp), q's only candidates are the 2 x 2 samples at q - (dx, dy) - {0, 1}: a lane takes a run
// of ROWS rows (neighbouring rows share a candidate row) and reads the 9 candidate columns of
// its ROWS + 1 candidate rows as aligned vec4 texels (grid points and grad_out), checking each candidate's corner. The other runs (windows of several
// displacements) are listed for gather_local_rest.comp: llvmpipe runs a branch no lane of a
// SIMD row takes, masked (and a loop at least once), so a second path here costs every run.
// -DSTORE64 stores the gradient as 64-bit pairs (llvmpipe stores one component at a time; the
// same bits). -DSTORE64W (with -DSTORE64) stores a row's 8 gradients as one u64vec4 (half the
// stores again). -DGROUP_ROWS=G: G lanes' row runs a group along y, so a group is G ROWS rows
// (llvmpipe's fixed cost is per group; the same lanes' work, the same bits).
// Groups: (runs / 64, H / (ROWS G) rounded up, N).
#ifndef GROUP_ROWS
#define GROUP_ROWS 1
#endif
layout(local_size_x = 64, local_size_y = GROUP_ROWS) in;
layout(rgba32f, binding = 0) readonly uniform imageBuffer gout4;  // four floats a texel
layout(rgba32f, binding = 1) readonly uniform imageBuffer grid4;  // two grid points a texel
layout(std430, binding = 2) readonly buffer Window { ivec4 window[]; };
#ifdef STORE64W
layout(std430, binding = 3) writeonly buffer Out { u64vec4 gin8[]; };  // o even: W % 8 == 0
#define PACK2(v) packUint2x32(floatBitsToUint(v))
#define STORE8(o, a, b) gin8[(o) / 2u] = u64vec4(PACK2(a.xy), PACK2(a.zw), PACK2(b.xy), PACK2(b.zw))
#elif defined(STORE64)
layout(std430, binding = 3) writeonly buffer Out { u64vec2 gin4[]; };
#define STORE4(i, v) gin4[i] = u64vec2(packUint2x32(floatBitsToUint(v.xy)), packUint2x32(floatBitsToUint(v.zw)))
#else
layout(std430, binding = 3) writeonly buffer Out { vec4 gin4[]; };
#define STORE4(i, v) gin4[i] = v
#endif
#ifndef STORE8
#define STORE8(o, a, b) STORE4(o, a); STORE4((o) + 1u, b)
#endif
layout(std430, binding = 4) buffer Rest { uint far_flag; uint rest_count; uint rest[]; };  // runs for gather_local_rest.comp
layout(push_constant) uniform Push {
  uint N; uint C; uint Hin; uint Win; uint Hout; uint Wout; uint align_corners; uint count;
  uint tiles_x; uint tiles_y;
} pc;
#define HN_GRID_PUSH_DECLARED
#include "bilinear.glsl"
#define TILE 16u
#ifndef ROWS
#define ROWS 2u  // rows a lane (dividing TILE)
#endif

// Texel i of a view, i clamped into it: the values of clamped texels are never added.
#define TEXEL(v, i) imageLoad(v, clamp(i, 0, imageSize(v) - 1))

void main() {
  uint rx = gl_GlobalInvocationID.x, qy = ROWS * gl_GlobalInvocationID.y, n = gl_WorkGroupID.z;  // rows qy .. qy + ROWS - 1
  if (rx >= pc.Win / 8u || qy >= pc.Hin) return;
  int W = int(pc.Win), H = int(pc.Hin), hw = H * W, qx0 = 8 * int(rx);
  uint rows_here = min(ROWS, pc.Hin - qy);
  ivec4 win = window[(n * pc.tiles_y + qy / TILE) * pc.tiles_x + uint(qx0) / TILE];  // both rows' tile
  uint out0 = (n * pc.C * uint(hw) + qy * uint(W) + uint(qx0)) / 4u;
  if (win.x == win.y && win.z == win.w) {
    int a = qx0 - win.x - 1;  // the first candidate column
    // Candidate rows s = 0, 1, 2 (samples above row qy, between the rows, below row qy + 1);
    // candidate m's weights for pixel m - 1 (its right corners 3 above, 1 below) and for pixel
    // m (its left corners 2 above, 0 below), and whether its corner is where the shift puts it.
    float al[ROWS + 1][9], ar[ROWS + 1][9], bl[ROWS + 1][9], br[ROWS + 1][9];
    bool ok[ROWS + 1][9];
    int g0[ROWS + 1];
    for (uint s = 0; s <= ROWS; ++s) {
      int py = int(qy) - win.z - 1 + int(s), row = clamp(py, 0, H - 1);
      int first = int(n) * hw + row * W + a, t0 = first >> 1;
      g0[s] = (int(n * pc.C) * hw + row * W + a) >> 2;
      vec2 pts[10];  // points 2 t0 .. 2 t0 + 9: candidate m is point m + (first & 1)
      for (int m = 0; m < 5; ++m) {
        vec4 t = TEXEL(grid4, t0 + m);
        pts[2 * m] = t.xy;
        pts[2 * m + 1] = t.zw;
      }
      for (int m = 0; m < 9; ++m) {
        vec2 g = (first & 1) != 0 ? pts[m + 1] : pts[m];
        Bilinear b = bilinear(g.x, g.y);
        ok[s][m] = py == row && a + m >= 0 && a + m < W && b.cx == qx0 + m - 1 && b.cy == int(qy) - 1 + int(s);
        al[s][m] = b.w[3];
        ar[s][m] = b.w[2];
        bl[s][m] = b.w[1];
        br[s][m] = b.w[0];
      }
    }
    uint r = uint(a) & 3u;
    for (uint c = 0; c < pc.C; ++c) {
      float gv[ROWS + 1][9];
      for (uint s = 0; s <= ROWS; ++s) {
        int t0 = g0[s] + int(c) * (hw / 4);
        vec4 t0v = TEXEL(gout4, t0), t1v = TEXEL(gout4, t0 + 1), t2v = TEXEL(gout4, t0 + 2);
        float f[12] = float[12](t0v.x, t0v.y, t0v.z, t0v.w, t1v.x, t1v.y, t1v.z, t1v.w, t2v.x, t2v.y, t2v.z, t2v.w);
        // float a + m: position r + m of the twelve, by selects (not an index): by r & 2, then r & 1
        float h[10];
        for (uint k = 0; k < 10u; ++k) h[k] = (r & 2u) != 0u ? f[k + 2u] : f[k];
        for (uint m = 0; m < 9u; ++m) gv[s][m] = (r & 1u) != 0u ? h[m + 1u] : h[m];
      }
      for (uint i = 0; i < ROWS; ++i) {  // input row qy + i: samples above in row i, below in row i + 1
        vec4 acc[2];
        for (uint j = 0; j < 8u; ++j) {
          float v = 0.0;
          // ascending p: above-left (corner 3), above-right (2), below-left (1), below-right (0)
          v = ok[i][j] ? v + al[i][j] * gv[i][j] : v;
          v = ok[i][j + 1u] ? v + ar[i][j + 1u] * gv[i][j + 1u] : v;
          v = ok[i + 1u][j] ? v + bl[i + 1u][j] * gv[i + 1u][j] : v;
          v = ok[i + 1u][j + 1u] ? v + br[i + 1u][j + 1u] * gv[i + 1u][j + 1u] : v;
          acc[j / 4u][j & 3u] = v;
        }
        if (i < rows_here) {
          uint o = out0 + c * uint(hw / 4) + i * uint(W / 4);
          STORE8(o, acc[0], acc[1]);
        }
      }
    }
  } else {
    uint run = (n * pc.Hin + qy) * (pc.Win / 8u) + rx, at = atomicAdd(rest_count, rows_here);
    for (uint i = 0; i < rows_here; ++i) rest[at + i] = run + i * (pc.Win / 8u);
  }
}
