#version 450
#extension GL_GOOGLE_include_directive : require
// d/d input per (n, c, y, x): sum over the pixel's sorted (p, corner) list of weight * grad_out,
// the weight recomputed exactly as the forward pass did. llvmpipe ends an invocation's loops
// after 65,535 iterations, so one pass sums at most `trips` entries, starting at entry
// first_entry of each list and continuing the sum already in gin (first_entry > 0; only the
// lists longer than one pass, listed by scan_sums, one invocation per list and channel): the same
// additions in the same order as one long loop, so the same bits.
#include "hn_index.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer G { float gout[]; };
layout(std430, binding = 1) readonly buffer Grid { vec2 grid[]; };
layout(std430, binding = 2) readonly buffer Offset { uint offset[]; };
layout(std430, binding = 3) readonly buffer Keys { uint keys[]; };
layout(std430, binding = 4) buffer Out { float gin[]; };
layout(std430, binding = 5) readonly buffer Longest { uint longest; uint nlong; uint long_list[]; };
layout(push_constant) uniform Push {
  uint N; uint C; uint Hin; uint Win; uint Hout; uint Wout; uint align_corners; uint count;
  uint first_entry; uint trips;
} pc;
#define HN_GRID_PUSH_DECLARED
#include "bilinear.glsl"
#ifdef QUADS
// The first pass with -DQUADS: one invocation per input pixel and four channels, which share
// the pixel's list, its keys, grid points and weights (a quarter of those loads and of the
// weight arithmetic); each channel adds the same terms in the same order as one invocation
// per element did, so the bits are the same.
void main() {
  uint i = hn_global_index();
  uint plane = pc.Hin * pc.Win, hw = pc.Hout * pc.Wout, T = pc.N * plane;
  if (i >= pc.count) return;  // count: T x ceil(C / 4)
  uint cq = i / T, t = i - cq * T, n = t / plane, c0 = 4u * cq;
  uint begin = offset[t], end = offset[t + 1u];
  uint e1 = end - begin > pc.trips ? begin + pc.trips : end;
  vec4 acc = vec4(0.0);
  uint g0 = (n * pc.C + c0) * hw;  // grad_out of channel c0 at pixel 0
  bvec4 live = lessThan(uvec4(c0) + uvec4(0u, 1u, 2u, 3u), uvec4(pc.C));
  for (uint e = begin; e < e1; ++e) {
    uint key = keys[e], p = key >> 2u, k = key & 3u;
    vec2 g = grid[n * hw + p];
    Bilinear b = bilinear(g.x, g.y);
    float w = b.w[k];
    acc.x += w * gout[g0 + p];
    if (live.y) acc.y += w * gout[g0 + hw + p];
    if (live.z) acc.z += w * gout[g0 + 2u * hw + p];
    if (live.w) acc.w += w * gout[g0 + 3u * hw + p];
  }
  uint o = (n * pc.C + c0) * plane + (t - n * plane);
  gin[o] = acc.x;
  if (live.y) gin[o + plane] = acc.y;
  if (live.z) gin[o + 2u * plane] = acc.z;
  if (live.w) gin[o + 3u * plane] = acc.w;
}
#else
void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  uint plane = pc.Hin * pc.Win, hw = pc.Hout * pc.Wout;
  uint t, nc;
  if (pc.first_entry == 0u) {  // one invocation per element (n, c, y, x)
    nc = i / plane;
    t = (nc / pc.C) * plane + i % plane;
  } else {  // later passes: one invocation per (long list, c)
    uint l = i / pc.C;
    if (l >= nlong) return;
    t = long_list[l];
    nc = (t / plane) * pc.C + i % pc.C;
    i = nc * plane + t % plane;
  }
  uint n = nc / pc.C;
  uint begin = offset[t], end = offset[t + 1u];
  if (pc.first_entry > 0u && end - begin <= pc.first_entry) return;  // list done in an earlier pass
  float acc = pc.first_entry == 0u ? 0.0 : gin[i];
  uint e0 = begin + pc.first_entry, e1 = end - e0 > pc.trips ? e0 + pc.trips : end;
  for (uint e = e0; e < e1; ++e) {
    uint key = keys[e], p = key >> 2u, k = key & 3u;
    vec2 g = grid[n * hw + p];
    Bilinear b = bilinear(g.x, g.y);
    acc += b.w[k] * gout[nc * hw + p];
  }
  gin[i] = acc;
}
#endif
