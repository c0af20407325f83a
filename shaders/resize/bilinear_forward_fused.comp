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
}
