#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#extension GL_KHR_shader_subgroup_ballot : require
// CPU-device (lavapipe) grad-weight over the shifted pack (tap_push.glsl):
//   dw[k][c][r][s] = sum over (n, p, q) of dy[n][k][p][q] * xs[s][n][c][p*sh + r*dh][q],
// a GEMM whose reduction runs along aligned vec4s of q (Q % 4 == 0): no bounds checks in
// the inner loop. Each invocation owns TC consecutive (c, r, s) columns for TK channels k;
// the TK dy vec4s of a step are the same for all lanes, so each of 8 subgroup lanes
// fetches TK/8 of them and subgroupBroadcast hands them round (a texel fetch costs about
// eight vec4 multiply-adds on llvmpipe; a broadcast is a register extract). Needs a
// subgroup size of at least 8 and all lanes active (columns past the end are clamped and
// not stored). Workgroup z takes the (n, p)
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
layout(binding = 0) uniform samplerBuffer dy;  // RGBA32F, rows of Q4v vec4s
layout(binding = 1) uniform samplerBuffer xs;  // RGBA32F shifted pack of x
layout(std430, binding = 2) writeonly buffer Part { float part[]; };
// dy of channel k0 + t, fetched by lane t % 8 as its (t / 8)-th.
#define TERM(t)                                                   \
  {                                                               \
    vec4 g = subgroupBroadcast(mine[(t) / 8], (t) % 8);           \
    [[unroll]] for (int j = 0; j < TC; j++) acc[t][j] += g * v[j]; \
  }
void main() {
  const uint rs = pc.R * pc.S, crs = pc.C * rs;
  const uint col0 = gl_GlobalInvocationID.x * TC;
  const uint k0 = gl_WorkGroupID.y * TK;
  const int plane = int(pc.Hp * pc.Q4v), slab = int(pc.N * pc.Cp) * plane;
  int cb[TC];  // where each column's x rows start, relative to the (n, p) row
  [[unroll]] for (int j = 0; j < TC; j++) {
    uint col = min(col0 + uint(j), crs - 1u);
    uint c = col / rs, r = (col % rs) / pc.S, s = col % pc.S;
    cb[j] = int(pc.off1 / 4u) + int(s) * slab + int(c) * plane + int(r * uint(pc.dh) * pc.Q4v);
  }
  // This lane's dy channels; channels past K read channel K-1 and are never stored.
  const int kplane = int(pc.P * pc.Q4v), lane = int(gl_SubgroupInvocationID & 7u);
  int kofs[TK / 8];
  [[unroll]] for (int u = 0; u < TK / 8; u++) kofs[u] = int(min(k0 + uint(lane + 8 * u), pc.K - 1u)) * kplane;
  vec4 acc[TK][TC];
  [[unroll]] for (int t = 0; t < TK; t++)
    [[unroll]] for (int j = 0; j < TC; j++) acc[t][j] = vec4(0.0);
  const uint row_end = min((gl_WorkGroupID.z + 1u) * pc.split_rows, pc.N * pc.P);
  for (uint row = gl_WorkGroupID.z * pc.split_rows; row < row_end; ++row) {
    const uint n = row / pc.P, p = row % pc.P;
    const int xrow = int(n * pc.Cp) * plane + int(p * uint(pc.sh) * pc.Q4v);
    const int dyrow = int(pc.off0 / 4u) + int(n * pc.K) * kplane + int(p * pc.Q4v);
    for (int q4 = 0; q4 < int(pc.Q4v); ++q4) {
      vec4 v[TC];
      [[unroll]] for (int j = 0; j < TC; j++) v[j] = texelFetch(xs, cb[j] + xrow + q4);
      vec4 mine[TK / 8];
      [[unroll]] for (int u = 0; u < TK / 8; u++) mine[u] = texelFetch(dy, dyrow + kofs[u] + q4);
      TERM(0) TERM(1) TERM(2) TERM(3) TERM(4) TERM(5) TERM(6) TERM(7)
#if TK > 8
      TERM(8) TERM(9) TERM(10) TERM(11) TERM(12) TERM(13) TERM(14) TERM(15)
#endif
    }
  }
  if (col0 >= crs) return;
  const uint base = pc.off2 + gl_WorkGroupID.z * pc.K * crs;
  [[unroll]] for (int t = 0; t < TK; t++) {
    if (k0 + uint(t) >= pc.K) break;
    [[unroll]] for (int j = 0; j < TC; j++)
      if (col0 + uint(j) < crs) part[base + (k0 + uint(t)) * crs + col0 + uint(j)] = dot(acc[t][j], vec4(1.0));
  }
}
