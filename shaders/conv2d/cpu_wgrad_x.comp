#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#ifdef STORE64
#extension GL_ARB_gpu_shader_int64 : require
#endif
// CPU-device (lavapipe) grad-weight over the shifted pack (tap_push.glsl):
//   dw[k][c][r][s] = sum over (n, p, q) of dy[n][k][p][q] * xs[n][c][s][p*sh + r*dh][q],
// a GEMM whose reduction runs along aligned vec4s of q (Q % 4 == 0): no bounds checks in
// the inner loop. Each invocation owns TC consecutive (c, r, s) columns for TK channels k;
// the TK dy vec4s of a step are the same for all lanes (subgroupBroadcast of one fetch
// per lane measured 3x slower than every lane fetching them). Workgroup z takes the (n, p)
// rows [z*split_rows, (z+1)*split_rows) and writes its own partial slice; reduce_splits adds
// the slices in a fixed order (no atomics: the same bits every run).
#include "tap_push.glsl"
#ifndef TK
#define TK 8
#endif
#ifndef TC
#define TC 4
#endif
layout(local_size_x = 64) in;
// imageLoad, not texelFetch: llvmpipe inlines it (see cpu_direct.comp).
layout(rgba32f, binding = 0) readonly uniform imageBuffer dy;  // rows of Q4v vec4s
layout(rgba32f, binding = 1) readonly uniform imageBuffer xs;  // shifted pack of x
#if defined(VEC_PART) || defined(PART_T)
// C*R*S % 4 == 0 and off2 % 4 == 0 (the host checks): each 4 columns stored as one vec4
// (every per-lane store is a scatter in llvmpipe; short reductions spend much on them).
#ifdef STORE64
// ... as two 64-bit halves: llvmpipe stores a lane's vector one component at a time, each with
// its own bounds check, so 4 floats in 2 components cost about half as much (shaderInt64).
#ifdef WIDE8
layout(std430, binding = 2) writeonly buffer Part8 { u64vec4 part8[]; };
#define HN_PAIR(a, b) packUint2x32(uvec2(floatBitsToUint(HN_SUM(a)), floatBitsToUint(HN_SUM(b))))
#else
layout(std430, binding = 2) writeonly buffer Part4 { u64vec2 part4[]; };
#endif
#define HN_PART4(a, b, c, d) \
  u64vec2(packUint2x32(uvec2(floatBitsToUint(a), floatBitsToUint(b))), packUint2x32(uvec2(floatBitsToUint(c), floatBitsToUint(d))))
#else
layout(std430, binding = 2) writeonly buffer Part4 { vec4 part4[]; };
#define HN_PART4(a, b, c, d) vec4(a, b, c, d)
#endif
#else
layout(std430, binding = 2) writeonly buffer Part { float part[]; };
#endif
void main() {
  const uint rs = pc.R * pc.S, crs = pc.C * rs;
#ifdef LANE_K
  // Lanes over (channel block, column group) together, for few or ragged columns (the stem's
  // 147 = 18.4 groups of 8 filled 19 of a workgroup's 64 lanes, so 3 of its 8-lane vectors, for
  // each channel block): one division a lane, the same sums.
  const uint cgroups = (crs + TC - 1u) / TC, gid = gl_GlobalInvocationID.x, kb = gid / cgroups;
  const uint col0 = (gid - kb * cgroups) * TC, k0 = kb * TK;
  if (k0 >= pc.K) return;
#else
  const uint col0 = gl_GlobalInvocationID.x * TC;
  if (col0 >= crs) return;
  const uint k0 = gl_WorkGroupID.y * TK;
#endif
  const int plane = int(pc.Hp * pc.Q4v), chan = int(pc.S) * plane;
  int cb[TC];  // where each column's x rows start, relative to the (n, p) row
#ifdef COL_WALK
  // Two divisions a lane, then the TC columns walked by selects: llvmpipe runs a per-lane
  // division as one scalar division a lane, and four a column were a large part of the short
  // reductions (batch 1, 1x1). Past crs, a column repeats the last one (as the clamp below).
  {
    const uint c0 = col0 / rs, rem = col0 - c0 * rs, r0 = rem / pc.S;
    const int R = int(pc.R), S = int(pc.S), rstep = int(uint(pc.dh) * pc.Q4v);
    int r = int(r0), s = int(rem - r0 * pc.S);
    int off = int(pc.off1 / 4u) + int(c0) * chan + s * plane + r * rstep;
    [[unroll]] for (int j = 0; j < TC; j++) {
      cb[j] = (j == 0 || col0 + uint(j) < crs) ? off : cb[max(j - 1, 0)];
      ++s;
      off += plane;
      const bool ws = s == S;
      off += ws ? rstep - S * plane : 0;
      s = ws ? 0 : s;
      r = ws ? r + 1 : r;
      const bool wr = r == R;
      off += wr ? chan - R * rstep : 0;
      r = wr ? 0 : r;
    }
  }
#else
  [[unroll]] for (int j = 0; j < TC; j++) {
    uint col = min(col0 + uint(j), crs - 1u);
    uint c = col / rs, r = (col % rs) / pc.S, s = col % pc.S;
    cb[j] = int(pc.off1 / 4u) + int(c) * chan + int(s) * plane + int(r * uint(pc.dh) * pc.Q4v);
  }
#endif
  // Channels past K read channel K-1 and are never stored.
  const int kplane = int(pc.P * pc.Q4v);
  int kofs[TK];
  [[unroll]] for (int t = 0; t < TK; t++) kofs[t] = int(min(k0 + uint(t), pc.K - 1u)) * kplane;
#ifdef PAIRS
  float acc[TK][TC];  // one sum a column
  [[unroll]] for (int t = 0; t < TK; t++)
    [[unroll]] for (int j = 0; j < TC; j++) acc[t][j] = 0.0;
#else
  vec4 acc[TK][TC];
  [[unroll]] for (int t = 0; t < TK; t++)
    [[unroll]] for (int j = 0; j < TC; j++) acc[t][j] = vec4(0.0);
#endif
  const uint row_end = min((gl_WorkGroupID.z + 1u) * pc.split_rows, pc.N * pc.P);
#ifdef FLAT_ROWS
  // One loop over (row, q4), the row moves made by selects: the nested row and column loops
  // measured slower on llvmpipe (as cpu_direct's tap loops).
  const uint row0 = gl_WorkGroupID.z * pc.split_rows;
  const int q4n = int(pc.Q4v);
#ifdef PAIRS
  const int steps = row0 < row_end ? int(row_end - row0) * (q4n / 2) : 0;
#else
  const int steps = row0 < row_end ? int(row_end - row0) * q4n : 0;
#endif
  uint n = row0 / pc.P, p = row0 % pc.P;
  int ximg = int(n * pc.Cp) * chan, xrow = int(p * uint(pc.sh) * pc.Q4v);  // image, row in it
  int dyrow = int(pc.off0 / 4u) + int(n * pc.K) * kplane + int(p * pc.Q4v);
  const int xstep = int(uint(pc.sh) * pc.Q4v), P = int(pc.P);
  int q4 = 0, pi = int(p);
  for (int step = 0; step < steps; ++step) {
    {
#else
  for (uint row = gl_WorkGroupID.z * pc.split_rows; row < row_end; ++row) {
    const uint n = row / pc.P, p = row % pc.P;
    const int xrow = int(n * pc.Cp) * chan + int(p * uint(pc.sh) * pc.Q4v);
    const int dyrow = int(pc.off0 / 4u) + int(n * pc.K) * kplane + int(p * pc.Q4v);
    for (int q4 = 0; q4 < int(pc.Q4v); ++q4) {
#endif
#ifdef PAIRS
      // Two column vec4s a trip (Q4v even), each column's eight products added in the lane
      // before its accumulator: a float a column is read and written once for eight products
      // (vec4 sums taking two products a trip measured 1.4-1.6x slower).
      vec4 v0[TC], v1[TC];
      [[unroll]] for (int j = 0; j < TC; j++) {
        v0[j] = imageLoad(xs, cb[j] + ximg + xrow + q4);
        v1[j] = imageLoad(xs, cb[j] + ximg + xrow + q4 + 1);
      }
      [[unroll]] for (int t = 0; t < TK; t++) {
        vec4 g0 = imageLoad(dy, dyrow + kofs[t] + q4), g1 = imageLoad(dy, dyrow + kofs[t] + q4 + 1);
        [[unroll]] for (int j = 0; j < TC; j++) {
          acc[t][j] += dot(g0, v0[j]) + dot(g1, v1[j]);
        }
      }
      ++q4;
#else
      vec4 v[TC];
#ifdef FLAT_ROWS
      [[unroll]] for (int j = 0; j < TC; j++) v[j] = imageLoad(xs, cb[j] + ximg + xrow + q4);
#else
      [[unroll]] for (int j = 0; j < TC; j++) v[j] = imageLoad(xs, cb[j] + xrow + q4);
#endif
      [[unroll]] for (int t = 0; t < TK; t++) {
        vec4 g = imageLoad(dy, dyrow + kofs[t] + q4);
        [[unroll]] for (int j = 0; j < TC; j++) acc[t][j] += g * v[j];
      }
#endif
#ifdef FLAT_ROWS
      // next q4; past the row's end, the next row; past an image's last row, the next image
      ++q4;
      const bool wq = q4 == q4n;
      q4 = wq ? 0 : q4;
      dyrow += wq ? q4n : 0;
      xrow += wq ? xstep : 0;
      pi = wq ? pi + 1 : pi;
      const bool wp = pi == P;
      pi = wp ? 0 : pi;
      xrow = wp ? 0 : xrow;
      ximg += wp ? int(pc.Cp) * chan : 0;
      dyrow += wp ? int(pc.K - 1u) * kplane : 0;
#endif
    }
  }
#ifdef PAIRS
#define HN_SUM(a) (a)
#else
#define HN_SUM(a) dot(a, vec4(1.0))
#endif
  const uint base = pc.off2 + gl_WorkGroupID.z * pc.K * crs;
#if defined(PART_T)
  // A partial slice laid out [column][k] (K % 4 == 0, off2 % 4 == 0: the host checks), so a
  // column's TK sums are whole vec4s where C*R*S is not (the stem's 147); reduce_splits_t
  // writes them back as [k][column].
  [[unroll]] for (int j = 0; j < TC; j++) {
    if (col0 + uint(j) >= crs) break;
    [[unroll]] for (int t = 0; t < TK; t += 4)
      if (k0 + uint(t) < pc.K)
        part4[(base + (col0 + uint(j)) * pc.K + k0 + uint(t)) / 4u] =
            HN_PART4(HN_SUM(acc[t][j]), HN_SUM(acc[t + 1][j]), HN_SUM(acc[t + 2][j]), HN_SUM(acc[t + 3][j]));
  }
#elif defined(VEC_PART) && defined(WIDE8)
  // C*R*S % 8 == 0, TC % 8 == 0 and off2 % 8 == 0 (the host checks): 8 columns a store, four
  // 64-bit components, so the per-lane part of each scatter is paid once for 8 sums.
  [[unroll]] for (int t = 0; t < TK; t++) {
    if (k0 + uint(t) >= pc.K) break;
    [[unroll]] for (int j = 0; j < TC; j += 8)
      if (col0 + uint(j) < crs)
        part8[(base + (k0 + uint(t)) * crs + col0 + uint(j)) / 8u] =
            u64vec4(HN_PAIR(acc[t][j], acc[t][j + 1]), HN_PAIR(acc[t][j + 2], acc[t][j + 3]),
                    HN_PAIR(acc[t][j + 4], acc[t][j + 5]), HN_PAIR(acc[t][j + 6], acc[t][j + 7]));
  }
#elif defined(VEC_PART)
  [[unroll]] for (int t = 0; t < TK; t++) {
    if (k0 + uint(t) >= pc.K) break;
    [[unroll]] for (int j = 0; j < TC; j += 4)
      if (col0 + uint(j) < crs)
        part4[(base + (k0 + uint(t)) * crs + col0 + uint(j)) / 4u] =
            HN_PART4(HN_SUM(acc[t][j]), HN_SUM(acc[t][j + 1]), HN_SUM(acc[t][j + 2]), HN_SUM(acc[t][j + 3]));
  }
#else
  [[unroll]] for (int t = 0; t < TK; t++) {
    if (k0 + uint(t) >= pc.K) break;
    [[unroll]] for (int j = 0; j < TC; j++)
      if (col0 + uint(j) < crs) part[base + (k0 + uint(t)) * crs + col0 + uint(j)] = HN_SUM(acc[t][j]);
  }
#endif
}
