#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// CPU-device (lavapipe) grad-weight as a GEMM, dw[k, (c,r,s)] = sum over (n,p,q) of
// dy[n,k,p,q] * x[n,c,p*sh-ph+r*dh, q*sw-pw+s*dw], split over the reduction: workgroup z
// takes output rows (n, p) [z*split_rows, (z+1)*split_rows) and writes its own partial
// slice (reduce_splits.comp adds them in a fixed order: no atomics, same bits every run).
// Each invocation owns 4 consecutive (c,r,s) columns (one vec4) for TK channels; lanes of a
// workgroup share the channel block, so the dy fetches repeat across lanes. No shared memory.
// VEC (unit column stride, W and Q multiples of 4): 4 output columns per step as vec4s of dy
// and x, each accumulator holding 4 per-column partial sums, added up at the end.
#include "conv_push.glsl"
#ifndef TK
#define TK 8
#endif
layout(local_size_x = 64) in;
// imageLoad on storage texel buffers: inlined by llvmpipe, unlike texelFetch (cpu_tile.comp).
#ifdef VEC
layout(rgba32f, binding = 0) readonly uniform imageBuffer dy;
layout(rgba32f, binding = 1) readonly uniform imageBuffer x;
#else
layout(r32f, binding = 0) readonly uniform imageBuffer dy;
layout(r32f, binding = 1) readonly uniform imageBuffer x;
#endif
layout(std430, binding = 2) writeonly buffer Part { float part[]; };
void main() {
  uint crs = pc.C * pc.R * pc.S, rs = pc.R * pc.S, hw = pc.H * pc.W;
  uint col0 = gl_GlobalInvocationID.x * 4u;
  if (col0 >= crs) return;
  uint k0 = gl_WorkGroupID.y * TK;
  // Where each of the 4 columns reads x, relative to the output position.
  uint xoff[4];
  int ry[4], sx[4];
  bool col_ok[4];
  [[unroll]] for (int j = 0; j < 4; j++) {
    uint col = min(col0 + j, crs - 1u);
    col_ok[j] = col0 + j < crs;
    xoff[j] = (col / rs) * hw;
    ry[j] = int((col % rs) / pc.S) * pc.dh - pc.ph;
    sx[j] = int(col % pc.S) * pc.dw - pc.pw;
  }
#ifdef VEC
  vec4 acc[TK][4];
  [[unroll]] for (int t = 0; t < TK; t++)
    [[unroll]] for (int j = 0; j < 4; j++) acc[t][j] = vec4(0.0);
  const int last = imageSize(x) - 1;
  int m[4];  // misalignment of each column's x reads: fixed, as q steps by 4
  [[unroll]] for (int j = 0; j < 4; j++) m[j] = sx[j] & 3;
  uint kmax = pc.K - 1u, pq = pc.P * pc.Q, q4n = pc.Q / 4u;
  uint row_end = min((gl_WorkGroupID.z + 1u) * pc.split_rows, pc.N * pc.P);
  for (uint row = gl_WorkGroupID.z * pc.split_rows; row < row_end; ++row) {
    uint n = row / pc.P, p = row % pc.P;
    uint dy_row4 = (pc.off0 + n * pc.K * pq + p * pc.Q) / 4u;
    int xrow[4];  // start of the x row each column reads, in elements, at column -m
    bool row_ok[4];
    [[unroll]] for (int j = 0; j < 4; j++) {
      int gy = int(p) * pc.sh + ry[j];
      row_ok[j] = col_ok[j] && gy >= 0 && gy < int(pc.H);
      xrow[j] = int(pc.off1 + n * pc.C * hw + xoff[j]) + clamp(gy, 0, int(pc.H) - 1) * int(pc.W) + sx[j] - m[j];
    }
    for (uint q4 = 0; q4 < q4n; ++q4) {
      vec4 v[4];
      [[unroll]] for (int j = 0; j < 4; j++) {
        int ia = (xrow[j] + int(q4) * 4) / 4;  // exact: xrow + 4 q4 is a multiple of 4
        vec4 a = imageLoad(x, clamp(ia, 0, last)), b = imageLoad(x, clamp(ia + 1, 0, last));
        vec4 c = m[j] == 0 ? a : m[j] == 1 ? vec4(a.yzw, b.x) : m[j] == 2 ? vec4(a.zw, b.xy) : vec4(a.w, b.xyz);
        ivec4 gx = ivec4(int(q4) * 4 + sx[j]) + ivec4(0, 1, 2, 3);
        bvec4 ok = bvec4(uvec4(greaterThanEqual(gx, ivec4(0))) & uvec4(lessThan(gx, ivec4(int(pc.W)))) &
                         uvec4(row_ok[j]));
        v[j] = mix(vec4(0.0), c, ok);
      }
      [[unroll]] for (int t = 0; t < TK; t++) {
        vec4 g = imageLoad(dy, int(dy_row4 + min(k0 + t, kmax) * (pq / 4u) + q4));
        [[unroll]] for (int j = 0; j < 4; j++) acc[t][j] += g * v[j];
      }
    }
  }
#define RESULT(t, j) dot(acc[t][j], vec4(1.0))
#else
  vec4 acc[TK];
  [[unroll]] for (int t = 0; t < TK; t++) acc[t] = vec4(0.0);
  uint kmax = pc.K - 1u, pq = pc.P * pc.Q;
  uint row_end = min((gl_WorkGroupID.z + 1u) * pc.split_rows, pc.N * pc.P);
  for (uint row = gl_WorkGroupID.z * pc.split_rows; row < row_end; ++row) {
    uint n = row / pc.P, p = row % pc.P;
    uint dy_row = pc.off0 + n * pc.K * pq + p * pc.Q;
    uint x_img = pc.off1 + n * pc.C * hw;
    int gy[4];
    bool row_ok[4];
    [[unroll]] for (int j = 0; j < 4; j++) {
      gy[j] = int(p) * pc.sh + ry[j];
      row_ok[j] = col_ok[j] && gy[j] >= 0 && gy[j] < int(pc.H);
    }
    for (uint q = 0; q < pc.Q; ++q) {
      vec4 v;
      [[unroll]] for (int j = 0; j < 4; j++) {
        int gx = int(q) * pc.sw + sx[j];
        bool ok = row_ok[j] && gx >= 0 && gx < int(pc.W);
        float t = imageLoad(x, int(ok ? x_img + xoff[j] + uint(gy[j]) * pc.W + uint(gx) : pc.off1)).x;
        v[j] = ok ? t : 0.0;
      }
      [[unroll]] for (int t = 0; t < TK; t++) {
        // Channels past K read channel K-1 and are never stored.
        float g = imageLoad(dy, int(dy_row + min(k0 + t, kmax) * pq + q)).x;
        acc[t] += g * v;
      }
    }
  }
#define RESULT(t, j) acc[t][j]
#endif
  uint base = pc.off2 + gl_WorkGroupID.z * pc.K * crs;
  [[unroll]] for (int t = 0; t < TK; t++) {
    if (k0 + t >= pc.K) break;
    [[unroll]] for (int j = 0; j < 4; j++)
      if (col_ok[j]) part[base + (k0 + t) * crs + col0 + j] = RESULT(t, j);
  }
}
