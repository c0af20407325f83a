#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Bilinear resize forward when upsampling both axes (OW >= W, OH >= H; W, OW and both window
// offsets multiples of 4), in one pass: the row terms of bilinear_forward_cols.comp kept in
// registers instead of a buffer. A lane makes four output columns (one vec4) over a band of R
// output rows. Upsampling moves the top source row by at most one per output row, so a lane
// holds the row terms of rows h0 and h0 + 1 and makes one new row term when h0 moves. The four
// columns read source columns within two neighbouring vec4s (OW >= W), so a row term is two
// vec4 loads and selects. The row terms and the output are the two-pass kernels' arithmetic in
// their order, so the bits are theirs. Lanes: (column quad, band) flattened, quads fastest;
// z = plane (count planes from the windows' offsets).
#include "bilinear_common.glsl"
layout(local_size_x = 64) in;
// -DTEXEL: read through an rgba32f storage texel buffer (ops/texel_input.hpp: llvmpipe
// inlines imageLoad), the same values.
#ifdef TEXEL
layout(rgba32f, binding = 0) readonly uniform imageBuffer x_t;
#define X4(i) imageLoad(x_t, int(i))
#else
layout(std430, binding = 0) readonly buffer X { vec4 x[]; };
#define X4(i) x[i]
#endif
layout(std430, binding = 1) writeonly buffer Y { vec4 y[]; };

// Element j (0..7) of the pair a, b.
float pick(vec4 a, vec4 b, uint j) {
  const vec4 v = j < 4u ? a : b;
  const uint e = j & 3u;
  return e == 0u ? v.x : (e == 1u ? v.y : (e == 2u ? v.z : v.w));
}

uint j0[4], j1[4];
float b0[4], b1[4];

#ifdef X2
// -DX2: an exact x2 (rw = rh = 0.5, align_corners off; the host checks). Output quad q's taps lie
// in input columns 2q - 1 .. 2q + 2, the window u: from vec4s q/2 - 1 and q/2 (q even) or q/2
// and q/2 + 1 (q odd), so four parity selects, not 8 picks of 7 selects. The taps in u are
// (0, 1), (1, 2), (1, 2), (2, 3), but (1, 2) for column 0 of quad 0 and (2, 2) for the last
// column (source_taps' floor at 0 and clamp at W - 1); the weights b0, b1 are source_taps' own.
vec4 row_term_x2(uint row, uint q) {
  const uint W4 = pc.W / 4u, p = q / 2u;
  const bool even = (q & 1u) == 0u;
  const vec4 vb = X4(row + p), vo = X4(row + (even ? max(p, 1u) - 1u : min(p + 1u, W4 - 1u)));
  const vec4 u = even ? vec4(vo.w, vb.x, vb.y, vb.z) : vec4(vb.y, vb.z, vb.w, vo.x);
  const bool first = q == 0u, last = q == pc.OW / 4u - 1u;
  vec4 t;
  t[0] = b0[0] * (first ? u[1] : u[0]) + b1[0] * (first ? u[2] : u[1]);
  t[1] = b0[1] * u[1] + b1[1] * u[2];
  t[2] = b0[2] * u[1] + b1[2] * u[2];
  t[3] = b0[3] * u[2] + b1[3] * (last ? u[2] : u[3]);
  return t;
}
#endif

// b0 x[h][w0] + b1 x[h][w1] of the four columns, from vec4s qa and qb of row h.
vec4 row_term(uint row, uint qa, uint qb) {
  const vec4 va = X4(row + qa), vb = X4(row + qb);
  vec4 t;
  [[unroll]] for (int c = 0; c < 4; ++c) t[c] = b0[c] * pick(va, vb, j0[c]) + b1[c] * pick(va, vb, j1[c]);
  return t;
}

void main() {
  const uint OW4 = pc.OW / 4u, W4 = pc.W / 4u, bands = (pc.OH + R - 1u) / R;
  const uint i = gl_GlobalInvocationID.x, q = i % OW4, band = i / OW4, plane = gl_GlobalInvocationID.z;
  if (band >= bands || plane >= pc.count) return;
  uint w0[4], w1[4];
  [[unroll]] for (int c = 0; c < 4; ++c) source_taps(pc.rw, 4u * q + uint(c), pc.W, w0[c], w1[c], b0[c], b1[c]);
  const uint qa = w0[0] / 4u, qb = min(qa + 1u, W4 - 1u);
  [[unroll]] for (int c = 0; c < 4; ++c) j0[c] = w0[c] - 4u * qa, j1[c] = w1[c] - 4u * qa;
  const uint xp = pc.in_off / 4u + plane * pc.H * W4, yp = pc.out_off / 4u + plane * pc.OH * OW4 + q;
  const uint oh0 = band * R, oh1 = min(oh0 + R, pc.OH);
#ifdef X2
  // And along y: output rows 2m and 2m + 1 take input rows (m - 1, m) and (m, m + 1) (row 0:
  // (0, 1); the last: (H - 1, H - 1), which the clamped next term gives), so one new row term
  // a pair and no branch: llvmpipe runs both sides of a branch under masks, so the loop below
  // makes a row term every row. The weights are source_taps' own, so the same bits.
  vec4 P = row_term_x2(xp + (oh0 > 0u ? oh0 / 2u - 1u : 0u) * W4, q), C = row_term_x2(xp + oh0 / 2u * W4, q);
  for (uint m = oh0 / 2u; 2u * m < oh1; ++m) {  // oh0, oh1 even
    const vec4 N = row_term_x2(xp + min(m + 1u, pc.H - 1u) * W4, q);
    uint h0, h1;
    float a0, a1;
    source_taps(pc.rh, 2u * m, pc.H, h0, h1, a0, a1);
    const bool first = m == 0u;
    y[yp + 2u * m * OW4] = a0 * (first ? C : P) + a1 * (first ? N : C);
    source_taps(pc.rh, 2u * m + 1u, pc.H, h0, h1, a0, a1);
    y[yp + (2u * m + 1u) * OW4] = a0 * C + a1 * N;
    P = C, C = N;
  }
#else
  uint hc0, hc1;
  float a0, a1;
  source_taps(pc.rh, oh0, pc.H, hc0, hc1, a0, a1);
  vec4 t0 = row_term(xp + hc0 * W4, qa, qb), t1 = row_term(xp + hc1 * W4, qa, qb);
  for (uint oh = oh0; oh < oh1; ++oh) {
    uint h0, h1;
    source_taps(pc.rh, oh, pc.H, h0, h1, a0, a1);
    if (h0 != hc0) {  // moved down by one row: the old h0 + 1 is the new h0
      t0 = t1, hc0 = hc1;
      if (h0 != hc0) t0 = row_term(xp + h0 * W4, qa, qb);  // never when upsampling; defined anyway
      t1 = row_term(xp + h1 * W4, qa, qb);
      hc0 = h0, hc1 = h1;
    }
    y[yp + oh * OW4] = a0 * t0 + a1 * t1;
  }
#endif
}
