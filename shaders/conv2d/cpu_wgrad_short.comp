#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#extension GL_ARB_gpu_shader_int64 : require
// CPU-device (lavapipe) grad-weight of a 1x1 layer whose split slices are short: exactly NSTEP
// steps of two column vec4s (the host checks; 1x1 2048->2048 @8x8 at batch 1: 8 rows of 2 vec4s,
// one split). cpu_wgrad_x keeps TK * TC sums a lane live across its step loop, so on llvmpipe
// every sum is loaded, blended with the loop mask and stored on every trip, for 8 products. Here
// the loop is turned round: a lane gathers its TC columns' x for all NSTEP steps once (the same
// gathers as there), then walks its TK channels in a loop, each channel's TC sums taking the
// whole reduction (unrolled) before they are stored and the next channel's begin. Each sum adds
// the same products in the same order as cpu_wgrad_wd* (PAIRS): with the same splits, the same
// bits. Columns are (c) of a 1x1 (R = S = 1); TC % 8 == 0, C % 8 == 0 and off2 % 8 == 0, so the
// sums are stored 8 a u64vec4 as cpu_wgrad_*v64w.
#include "tap_push.glsl"
#ifndef TK
#define TK 32
#endif
#ifndef TC
#define TC 16
#endif
#ifndef NSTEP
#define NSTEP 8
#endif
layout(local_size_x = 64) in;
// imageLoad, not texelFetch: llvmpipe inlines it (see cpu_direct.comp).
layout(rgba32f, binding = 0) readonly uniform imageBuffer dy;  // rows of Q4v vec4s
layout(rgba32f, binding = 1) readonly uniform imageBuffer xs;  // x (or its pack), S = 1
layout(std430, binding = 2) writeonly buffer Part8 { u64vec4 part8[]; };
#define HN_PAIR(a, b) packUint2x32(uvec2(floatBitsToUint(a), floatBitsToUint(b)))
void main() {
  const uint crs = pc.C;
  const uint col0 = gl_GlobalInvocationID.x * TC;
  if (col0 >= crs) return;
  const uint k0 = gl_WorkGroupID.y * TK;
  const int plane = int(pc.Hp * pc.Q4v), kplane = int(pc.P * pc.Q4v);
  // The steps' offsets (row, column pair) as cpu_wgrad_x's FLAT_ROWS walk makes them.
  int xo[NSTEP], yo[NSTEP];
  {
    const uint row0 = gl_WorkGroupID.z * pc.split_rows;
    uint n = row0 / pc.P, p = row0 % pc.P;
    int ximg = int(pc.off1 / 4u) + int(n * pc.Cp) * plane, xrow = int(p * uint(pc.sh) * pc.Q4v);
    int dyrow = int(pc.off0 / 4u) + int(n * pc.K) * kplane + int(p * pc.Q4v);
    const int q4n = int(pc.Q4v), xstep = int(uint(pc.sh) * pc.Q4v), P = int(pc.P);
    int q4 = 0, pi = int(p);
    [[unroll]] for (int s = 0; s < NSTEP; s++) {
      xo[s] = ximg + xrow + q4;
      yo[s] = dyrow + q4;
      q4 += 2;
      const bool wq = q4 == q4n;
      q4 = wq ? 0 : q4;
      dyrow += wq ? q4n : 0;
      xrow += wq ? xstep : 0;
      pi = wq ? pi + 1 : pi;
      const bool wp = pi == P;
      pi = wp ? 0 : pi;
      xrow = wp ? 0 : xrow;
      ximg += wp ? int(pc.Cp) * plane : 0;
      dyrow += wp ? int(pc.K - 1u) * kplane : 0;
    }
  }
  // Every x operand of the lane's columns (past crs, the last column again; never stored).
  vec4 v0[NSTEP][TC], v1[NSTEP][TC];
  [[unroll]] for (int j = 0; j < TC; j++) {
    const int cb = int(min(col0 + uint(j), crs - 1u)) * plane;
    [[unroll]] for (int s = 0; s < NSTEP; s++) {
      v0[s][j] = imageLoad(xs, cb + xo[s]);
      v1[s][j] = imageLoad(xs, cb + xo[s] + 1);
    }
  }
  const uint base = pc.off2 + gl_WorkGroupID.z * pc.K * crs;
  const uint k_end = min(k0 + uint(TK), pc.K);
  for (uint k = k0; k < k_end; ++k) {
    const int ko = int(k) * kplane;
    float acc[TC];
    [[unroll]] for (int j = 0; j < TC; j++) acc[j] = 0.0;
    [[unroll]] for (int s = 0; s < NSTEP; s++) {
      const vec4 g0 = imageLoad(dy, yo[s] + ko), g1 = imageLoad(dy, yo[s] + ko + 1);
      [[unroll]] for (int j = 0; j < TC; j++) acc[j] += dot(g0, v0[s][j]) + dot(g1, v1[s][j]);
    }
    [[unroll]] for (int j = 0; j < TC; j += 8)
      if (col0 + uint(j) < crs)
        part8[(base + k * crs + col0 + uint(j)) / 8u] =
            u64vec4(HN_PAIR(acc[j], acc[j + 1]), HN_PAIR(acc[j + 2], acc[j + 3]), HN_PAIR(acc[j + 4], acc[j + 5]),
                    HN_PAIR(acc[j + 6], acc[j + 7]));
  }
}
