#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Bilinear resize backward, first of two separable passes: t[plane][oh][w] = the sum over the
// output columns ow that tap input column w, ascending, of their column weight times
// dy[plane][oh][ow] (the inner sum of the one-pass gather this replaces, in its order).
// A lane makes four consecutive columns (a quad) of t in four consecutive output rows (rows
// of t padded to W4, a multiple of 4): each candidate column's taps are computed once for the
// 16 sums. Grid: x = row quad, y = column quad, z = plane, so the candidate columns and their
// taps are the same for the whole group.
#include "bilinear_candidates.glsl"
// 8 row quads (one SIMD row of llvmpipe) by 8 planes a group.
layout(local_size_x = 8, local_size_y = 1, local_size_z = 8) in;
#ifdef VEC4
// OW and the window's offset are multiples of 4: dy is read four columns a load (llvmpipe
// pays about the same for a vec4 load as for a scalar one).
// -DTEXEL: read through an rgba32f storage texel buffer (ops/texel_input.hpp: llvmpipe
// inlines imageLoad), the same values.
#ifdef TEXEL
layout(rgba32f, binding = 0) readonly uniform imageBuffer dy_t;
#define DY4(i) imageLoad(dy_t, int(i))
#else
layout(std430, binding = 0) readonly buffer DY { vec4 dy[]; };
#define DY4(i) dy[i]
#endif
#else
layout(std430, binding = 0) readonly buffer DY { float dy[]; };
#endif
layout(std430, binding = 1) writeonly buffer T { vec4 t[]; };

vec4 s[4];  // the lane's sums, one quad a row

// Output column ow's taps on the quad's columns w .. w+3: their weights (tap) and which of
// them it reaches (reach). Where ow does not reach a column the sum gains nothing (mix
// selects, it does not add), so the skip's bits.
void taps_on_quad(uint ow, uint w, out vec4 tap, out bvec4 reach) {
  uint j0, j1;
  float m0, m1;
  source_taps(pc.rw, ow, pc.W, j0, j1, m0, m1);
  uvec4 wc = uvec4(w) + uvec4(0u, 1u, 2u, 3u);
  bvec4 r0 = equal(uvec4(j0), wc), r1 = equal(uvec4(j1), wc);
  tap = mix(vec4(0.0), vec4(m0), r0) + mix(vec4(0.0), vec4(m1), r1);
  reach = bvec4(uvec4(r0) | uvec4(r1));
}

void main() {
  uint rq = gl_GlobalInvocationID.x, q = gl_GlobalInvocationID.y, plane = gl_GlobalInvocationID.z;
  const uint W4 = (pc.W + 3u) / 4u;
  if (4u * rq >= pc.OH || plane >= pc.count) return;  // count: planes in this dispatch
  const uint oh0 = 4u * rq, rows = min(4u, pc.OH - oh0);
  uint w = 4u * q, lo, hi, unused;
  candidates(pc.rw, w, pc.OW, lo, unused);
  candidates(pc.rw, w + 3u, pc.OW, unused, hi);
  for (uint r = 0u; r < 4u; ++r) s[r] = vec4(0.0);
#if defined(VEC4) && defined(COMPONENT_SKIP)
  // Each candidate column reaches at most two of the quad's columns, and which it reaches is
  // the same for the whole group (the taps depend on the column quad only), so the sums skip
  // the others by uniform branches instead of adding mix()'s zeros to all four: a sum that
  // starts at +0 is never -0, so adding +0 leaves its bits, and skipping it keeps them.
  uint row = (pc.in_off + (plane * pc.OH + oh0) * pc.OW) / 4u, OW4 = pc.OW / 4u;
  for (uint c = lo / 4u; 4u * c < hi; ++c) {
    vec4 g[4];
    [[unroll]] for (uint r = 0u; r < 4u; ++r) {
      g[r] = vec4(0.0);
      if (r < rows) g[r] = DY4(row + r * OW4 + c);
    }
    [[unroll]] for (uint k = 0u; k < 4u; ++k) {
      vec4 tap;
      bvec4 reach;
      taps_on_quad(4u * c + k, w, tap, reach);
      [[unroll]] for (uint e = 0u; e < 4u; ++e) {
        if (!reach[e]) continue;
        [[unroll]] for (uint r = 0u; r < 4u; ++r) s[r][e] += tap[e] * g[r][k];
      }
    }
  }
#elif defined(VEC4)
  uint row = (pc.in_off + (plane * pc.OH + oh0) * pc.OW) / 4u, OW4 = pc.OW / 4u;
  for (uint c = lo / 4u; 4u * c < hi; ++c) {
    vec4 g[4];
    for (uint r = 0u; r < rows; ++r) g[r] = DY4(row + r * OW4 + c);
    for (uint k = 0u; k < 4u; ++k) {  // candidates beyond [lo, hi) reach none of the four
      vec4 tap;
      bvec4 reach;
      taps_on_quad(4u * c + k, w, tap, reach);
      if (!any(reach)) continue;
      for (uint r = 0u; r < rows; ++r) s[r] += mix(vec4(0.0), tap * g[r][k], reach);
    }
  }
#else
  uint row = pc.in_off + (plane * pc.OH + oh0) * pc.OW;
  for (uint ow = lo; ow < hi; ++ow) {
    vec4 tap;
    bvec4 reach;
    taps_on_quad(ow, w, tap, reach);
    if (!any(reach)) continue;
    for (uint r = 0u; r < rows; ++r) s[r] += mix(vec4(0.0), tap * dy[row + r * pc.OW + ow], reach);
  }
#endif
  for (uint r = 0u; r < rows; ++r) t[pc.out_off / 4u + (plane * pc.OH + oh0 + r) * W4 + q] = s[r];
}
