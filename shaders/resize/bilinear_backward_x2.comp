#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Bilinear resize backward for an exact x2 upsampling (OH = 2H, OW = 2W, align_corners off,
// so rh = rw = 0.5; W a multiple of 4) in one pass, without the column-sum buffer: at x2 the
// outputs that tap input column w with a nonzero weight are 2w - 1 .. 2w + 2 (those inside the
// image; output 0 also reaches column 1, with weight 0), and likewise for rows, so a lane
// needs no candidate scan. Lane: four input columns (one vec4 of
// dx) over a band of R input rows. For each input row h it makes the column sums t of output
// rows 2h + 1 and 2h + 2 (rows 2h - 1 and 2h are the previous row's), each t component the
// columns pass's sum (its taps from source_taps, in ascending ow, from 0), then dx as the rows
// pass does (its row weights, ascending oh, from 0): the same sums, so the two-pass bits for
// finite inputs (a term of weight 0 added or not: +-0 added to a sum that starts at +0, so is
// never -0, leaves it). Lanes: (column quad, band) flattened, quads fastest; z = plane.
#include "bilinear_common.glsl"
layout(local_size_x = 64) in;
layout(rgba32f, binding = 0) readonly uniform imageBuffer dy_t;
layout(std430, binding = 1) writeonly buffer DX { vec4 dx[]; };

float ctap[4][4];  // column taps: [e][k] for output column 2 (w + e) - 1 + k

// The quad's column sums of output row oh (clamped into the plane; its weight is then 0).
vec4 col_sums(uint plane_row0, int oh, uint q, uint OW4) {
  const uint row = plane_row0 + uint(clamp(oh, 0, int(pc.OH) - 1)) * OW4;
  // Output columns 8q - 4 .. 8q + 11: vec4s 2q - 1 .. 2q + 2 (clamped at the plane's sides).
  vec4 v[4];
  v[0] = imageLoad(dy_t, int(row + (q > 0u ? 2u * q - 1u : 0u)));
  v[1] = imageLoad(dy_t, int(row + 2u * q));
  v[2] = imageLoad(dy_t, int(row + 2u * q + 1u));
  v[3] = imageLoad(dy_t, int(row + min(2u * q + 2u, OW4 - 1u)));
  vec4 t;
  [[unroll]] for (int e = 0; e < 4; ++e) {
    float s = 0.0;
    [[unroll]] for (int k = 0; k < 4; ++k) {
      const int j = 2 * e + k + 3;  // output column 2 (4q + e) - 1 + k in the window from 8q - 4
      s += ctap[e][k] * v[j >> 2][j & 3];
    }
    t[e] = s;
  }
  return t;
}

// Input row h's weight of output row oh, as the rows pass (0 outside the plane).
float row_weight(int oh, uint h) {
  if (oh < 0 || oh >= int(pc.OH)) return 0.0;
  uint i0, i1;
  float l0, l1;
  source_taps(pc.rh, uint(oh), pc.H, i0, i1, l0, l1);
  return (i0 == h ? l0 : 0.0) + (i1 == h ? l1 : 0.0);
}

void main() {
  const uint W4 = pc.W / 4u, OW4 = pc.OW / 4u, bands = (pc.H + R - 1u) / R;
  const uint i = gl_GlobalInvocationID.x, q = i % W4, band = i / W4, plane = gl_GlobalInvocationID.z;
  if (band >= bands || plane >= pc.count) return;  // count: planes in this dispatch
  [[unroll]] for (int e = 0; e < 4; ++e)
    [[unroll]] for (int k = 0; k < 4; ++k) {
      const int ow = 2 * (4 * int(q) + e) - 1 + k, w = 4 * int(q) + e;
      float tap = 0.0;
      if (ow >= 0 && ow < int(pc.OW)) {
        uint j0, j1;
        float m0, m1;
        source_taps(pc.rw, uint(ow), pc.W, j0, j1, m0, m1);
        // taps_on_quad's weight: mix(0, m0, reach0) + mix(0, m1, reach1).
        tap = (j0 == uint(w) ? m0 : 0.0) + (j1 == uint(w) ? m1 : 0.0);
      }
      ctap[e][k] = tap;
    }
  const uint row0 = pc.in_off / 4u + plane * pc.OH * OW4;
  const uint h0 = band * R, h1 = min(h0 + R, pc.H);
  const uint out0 = pc.out_off / 4u + plane * pc.H * W4 + q;
  vec4 ta = col_sums(row0, 2 * int(h0) - 1, q, OW4), tb = col_sums(row0, 2 * int(h0), q, OW4);
  for (uint h = h0; h < h1; ++h) {
    const int o = 2 * int(h);
    const vec4 tc = col_sums(row0, o + 1, q, OW4), td = col_sums(row0, o + 2, q, OW4);
    vec4 s = vec4(0.0);
    s += row_weight(o - 1, h) * ta;
    s += row_weight(o, h) * tb;
    s += row_weight(o + 1, h) * tc;
    s += row_weight(o + 2, h) * td;
    dx[out0 + h * W4] = s;
    ta = tc, tb = td;
  }
}
