#version 450
#extension GL_GOOGLE_include_directive : require
// Bilinear resize backward, second pass: dx[plane][h][w] = the sum over the output rows oh
// that tap input row h, ascending, of their row weight times t[plane][oh][w] (the first
// pass's column sums), the one-pass gather's outer sum in its order, so its bits. A lane makes
// four consecutive columns from one vec4 of t a row; grid x = column quad, y = input row
// (so the row taps are the same for the whole group), z = plane.
#include "bilinear_candidates.glsl"
// 8 columns (one SIMD row of llvmpipe) by 8 planes a group: rows are often only a few vec4s
// wide, and 64 lanes along them left most of a group idle.
layout(local_size_x = 8, local_size_y = 1, local_size_z = 8) in;
// -DTEXEL: read through an rgba32f storage texel buffer (ops/texel_input.hpp: llvmpipe
// inlines imageLoad), the same values.
#ifdef TEXEL
layout(rgba32f, binding = 0) readonly uniform imageBuffer t_t;
#define T4(i) imageLoad(t_t, int(i))
#else
layout(std430, binding = 0) readonly buffer T { vec4 t[]; };
#define T4(i) t[i]
#endif
#ifdef VEC4
layout(std430, binding = 1) writeonly buffer DX { vec4 dx[]; };  // W and the offset: multiples of 4
#else
layout(std430, binding = 1) writeonly buffer DX { float dx[]; };
#endif

void main() {
  uint q = gl_GlobalInvocationID.x, h = gl_GlobalInvocationID.y, plane = gl_GlobalInvocationID.z;
  const uint W4 = (pc.W + 3u) / 4u;
  if (q >= W4 || plane >= pc.count) return;  // count: planes in this dispatch
  uint lo, hi;
  candidates(pc.rh, h, pc.OH, lo, hi);
  uint tb = pc.in_off / 4u + plane * pc.OH * W4 + q;
  vec4 s = vec4(0.0);
#ifdef EXACT_RANGE
  // The taps' rows rise with oh (i0 <= i1 <= i0 + 1), so the rows reaching h are one run: skip
  // the candidates before it with the taps alone and stop after it. llvmpipe runs a branch
  // as masks, not jumps, so a skipped candidate of the loop below still paid its load; here
  // only the run loads (4 of 10 candidates at x2), and adds in the same order, so the same bits.
  // h is the group's, so every lane leaves the loops together.
  uint oh = lo;
  for (; oh < hi; ++oh) {
    uint i0, i1;
    float l0, l1;
    source_taps(pc.rh, oh, pc.H, i0, i1, l0, l1);
    if (i1 >= h) break;
  }
  for (; oh < hi; ++oh) {
    uint i0, i1;
    float l0, l1;
    source_taps(pc.rh, oh, pc.H, i0, i1, l0, l1);
    if (i0 > h) break;
#else
  for (uint oh = lo; oh < hi; ++oh) {
    uint i0, i1;
    float l0, l1;
    source_taps(pc.rh, oh, pc.H, i0, i1, l0, l1);
#endif
    if (i0 != h && i1 != h) continue;
    float wh = (i0 == h ? l0 : 0.0) + (i1 == h ? l1 : 0.0);
    s += wh * T4(tb + oh * W4);
  }
#ifdef VEC4
  dx[(pc.out_off + (plane * pc.H + h) * pc.W) / 4u + q] = s;
#else
  uint o = pc.out_off + (plane * pc.H + h) * pc.W + 4u * q;
  dx[o] = s.x;
  if (4u * q + 1u < pc.W) dx[o + 1u] = s.y;
  if (4u * q + 2u < pc.W) dx[o + 2u] = s.z;
  if (4u * q + 3u < pc.W) dx[o + 3u] = s.w;
#endif
}
