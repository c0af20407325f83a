#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// CPU-device (lavapipe) grad-weight over ONE padded copy of x instead of the S shifted copies
// (tap_push.glsl's pack with S = 1, sw = 1, pw = LPAD), compiled for the column stride SW,
// taps NS, dilation DW and padding PW (the 7x7/2 stem; 3x3 at stride 1):
//   xp[n][c][row][e] = x[n][c][row - ph][e - LPAD]   (zero outside), pc.cols vec4s a row.
// A lane owns TP whole (c, r) rows of NS taps. The NS tap vec4s of column vec4s q4 and q4 + 1,
//   x[SW*q + DW*s - PW] for q = 4*q4 .. 4*q4 + 7,
// all lie in the RAW raw vec4s from SW*q4 of xp, so a (c, r) row takes RAW gathers for the
// 2*NS tap vec4s of a step (the stem 6 for 14, 3x3 4 for 6); picking components is free in
// llvmpipe's SoA code. Otherwise as cpu_wgrad_x.comp's PAIRS kernel (lanes over channel
// block and column group, two column vec4s a trip, a float sum a column): the same products
// added in the same order, so its bits.
#include "tap_push.glsl"
#ifndef TK
#define TK 16
#endif
#ifndef TP
#define TP 3
#endif
#ifndef NS
#define NS 7
#endif
#ifndef PW
#define PW 3
#endif
#ifndef SW
#define SW 2
#endif
#ifndef DW
#define DW 1
#endif
#define LPAD ((PW + 3) / 4 * 4)
#define TC (TP * NS)
// raw vec4s a step: the last element read, 7*SW + (NS - 1)*DW + LPAD - PW, is in the last one
#define RAW ((7 * SW + (NS - 1) * DW + LPAD - PW) / 4 + 1)
layout(local_size_x = 64) in;
layout(rgba32f, binding = 0) readonly uniform imageBuffer dy;  // rows of Q4v vec4s
layout(rgba32f, binding = 1) readonly uniform imageBuffer xp;  // the padded copy of x
layout(std430, binding = 2) writeonly buffer Part { float part[]; };

// Element e of a (c, r) row's raw vec4s (e a constant once the loops are unrolled).
#define RAW_AT(a, j, e) a[j][(e) >> 2][(e) & 3]

void main() {
  const uint pairs = pc.C * pc.R, crs = pairs * uint(NS);
  const uint pgroups = (pairs + TP - 1u) / TP, gid = gl_GlobalInvocationID.x, kb = gid / pgroups;
  const uint pair0 = (gid - kb * pgroups) * TP, k0 = kb * TK;
  if (k0 >= pc.K) return;
  const int pitch = int(pc.cols), plane = int(pc.Hp) * pitch;
  int xb[TP];  // where each (c, r) row's source rows start, relative to the (n, p) row
  [[unroll]] for (int j = 0; j < TP; j++) {
    const uint pr = min(pair0 + uint(j), pairs - 1u), c = pr / pc.R, r = pr - c * pc.R;
    xb[j] = int(pc.off1 / 4u) + int(c) * plane + int(r * uint(pc.dh)) * pitch;
  }
  // Channels past K read channel K-1 and are never stored.
  const int kplane = int(pc.P * pc.Q4v);
  int kofs[TK];
  [[unroll]] for (int t = 0; t < TK; t++) kofs[t] = int(min(k0 + uint(t), pc.K - 1u)) * kplane;
  float acc[TK][TC];
  [[unroll]] for (int t = 0; t < TK; t++)
    [[unroll]] for (int j = 0; j < TC; j++) acc[t][j] = 0.0;
  const uint row0 = gl_WorkGroupID.z * pc.split_rows;
  const uint row_end = min(row0 + pc.split_rows, pc.N * pc.P);
  const int q4n = int(pc.Q4v);
  const int steps = row0 < row_end ? int(row_end - row0) * (q4n / 2) : 0;
  uint n = row0 / pc.P, p = row0 % pc.P;
  int ximg = int(n * pc.C) * plane, xrow = int(p * uint(pc.sh)) * pitch;
  int dyrow = int(pc.off0 / 4u) + int(n * pc.K) * kplane + int(p * pc.Q4v);
  const int xstep = pc.sh * pitch, P = int(pc.P);
  int q4 = 0, pi = int(p);
  for (int step = 0; step < steps; ++step) {
    vec4 a[TP][RAW];
    [[unroll]] for (int j = 0; j < TP; j++)
      [[unroll]] for (int m = 0; m < RAW; m++) a[j][m] = imageLoad(xp, xb[j] + ximg + xrow + SW * q4 + m);
    vec4 v0[TC], v1[TC];
    [[unroll]] for (int j = 0; j < TP; j++)
      [[unroll]] for (int s = 0; s < NS; s++) {
        const int e = DW * s + LPAD - PW;  // tap s of column q = 4*q4: element e + SW*(q - 4*q4)
        v0[j * NS + s] = vec4(RAW_AT(a, j, e), RAW_AT(a, j, e + SW), RAW_AT(a, j, e + 2 * SW), RAW_AT(a, j, e + 3 * SW));
        v1[j * NS + s] = vec4(RAW_AT(a, j, e + 4 * SW), RAW_AT(a, j, e + 5 * SW), RAW_AT(a, j, e + 6 * SW),
                              RAW_AT(a, j, e + 7 * SW));
      }
    [[unroll]] for (int t = 0; t < TK; t++) {
      vec4 g0 = imageLoad(dy, dyrow + kofs[t] + q4), g1 = imageLoad(dy, dyrow + kofs[t] + q4 + 1);
      [[unroll]] for (int j = 0; j < TC; j++) acc[t][j] += dot(g0, v0[j]) + dot(g1, v1[j]);
    }
    // next pair of column vec4s; past the row's end, the next row; past an image's last row,
    // the next image (selects, as cpu_wgrad_x's FLAT_ROWS)
    q4 += 2;
    const bool wq = q4 == q4n;
    q4 = wq ? 0 : q4;
    dyrow += wq ? q4n : 0;
    xrow += wq ? xstep : 0;
    pi = wq ? pi + 1 : pi;
    const bool wp = pi == P;
    pi = wp ? 0 : pi;
    xrow = wp ? 0 : xrow;
    ximg += wp ? int(pc.C) * plane : 0;
    dyrow += wp ? int(pc.K - 1u) * kplane : 0;
  }
  const uint base = pc.off2 + gl_WorkGroupID.z * pc.K * crs, col0 = pair0 * uint(NS);
  [[unroll]] for (int t = 0; t < TK; t++) {
    if (k0 + uint(t) >= pc.K) break;
    [[unroll]] for (int j = 0; j < TC; j++)
      if (pair0 + uint(j / NS) < pairs) part[base + (k0 + uint(t)) * crs + col0 + uint(j)] = acc[t][j];
  }
}
