#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// 1-D correlation along y for widths that are multiples of 4: a lane makes one vec4 column of
// M output rows. The taps go four at a time (kq: zero-padded to S vec4s) over a window of
// M + 3 input rows that slides four rows a step: M - 1 + 4 S vec4 loads for 4 M outputs
// instead of 4 M (2 r + 1). Each output adds its taps in increasing order from 0, as
// filter1d.comp (a padded zero tap adds +0). Without -DBORDER every row a lane reads must lie
// inside the plane (the host dispatches the border row tiles separately with -DBORDER).
layout(local_size_x = 64) in;  // a vector: 8 columns of one row tile
#ifdef TEXEL
// -DTEXEL: the input through a storage texel buffer (rgba32f): llvmpipe inlines imageLoad,
// while a per-lane storage-buffer load is a scalar load a lane.
layout(rgba32f, binding = 0) readonly uniform imageBuffer srct;
#define LD(i) imageLoad(srct, int(i))
#else
layout(std430, binding = 0) readonly buffer Src { vec4 src[]; };
#define LD(i) src[i]
#endif
layout(std430, binding = 1) readonly buffer Taps { vec4 kq[]; };
layout(std430, binding = 2) writeonly buffer Dst { vec4 dst[]; };
// Row tiles t0 + y < t1 of M rows; r: the radius.
layout(push_constant) uniform Push { uint W4; uint H; uint planes; int r; int S; uint border; uint t0; uint t1; } pc;

#ifdef BORDER
#include "border_map.glsl"
vec4 fetch(uint base, int y) {
  const int yr = border_map(y, int(pc.H));
  return yr < 0 ? vec4(0.0) : LD(base + uint(yr) * pc.W4);
}
#else
vec4 fetch(uint base, int y) { return LD(base + uint(y) * pc.W4); }
#endif

void main() {
  const uint q = gl_GlobalInvocationID.x, tile = pc.t0 + gl_GlobalInvocationID.y, plane = gl_GlobalInvocationID.z;
  if (q >= pc.W4 || tile >= pc.t1 || plane >= pc.planes) return;
  const uint base = plane * pc.H * pc.W4 + q;
  const int y0 = int(tile) * M, ya = y0 - pc.r;
  vec4 win[M + 3], acc[M];
  [[unroll]] for (int m = 0; m < M; ++m) acc[m] = vec4(0.0);
  [[unroll]] for (int j = 0; j < M - 1; ++j) win[j] = fetch(base, ya + j);
  for (int s = 0; s < pc.S; ++s) {  // window: rows ya + 4 s .. ya + 4 s + M + 2
    [[unroll]] for (int d = 0; d < 4; ++d) win[M - 1 + d] = fetch(base, ya + 4 * s + M - 1 + d);
#ifdef CENTRAL
    // -DCENTRAL: the taps {-0.5, 0, 0.5} (S = 1, the host checks) fixed, as filter_fused.comp's
    // YT 3: 0.5 (c - a) is filter1d.comp's sum of -0.5 a, +-0 and 0.5 c for finite inputs (exact
    // scalings by 0.5), with 2 vec4 operations an output instead of 4 multiply-adds.
    [[unroll]] for (int m = 0; m < M; ++m) acc[m] = 0.5 * (win[m + 2] - win[m]);
#else
    const vec4 k = kq[s];
    [[unroll]] for (int m = 0; m < M; ++m)
      [[unroll]] for (int d = 0; d < 4; ++d) acc[m] += k[d] * win[m + d];
#endif
    [[unroll]] for (int j = 0; j < M - 1; ++j) win[j] = win[j + 4];
  }
  [[unroll]] for (int m = 0; m < M; ++m)
    if (y0 + m < int(pc.H)) dst[base + uint(y0 + m) * pc.W4] = acc[m];
}
