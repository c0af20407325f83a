#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Central difference along y, 0.5 (c - a) with a and c the rows above and below, for widths
// that are multiples of 4, streamed: a lane makes one vec4 column of M output rows, loading each
// input row once and storing each output as soon as its two rows are in, so only three rows are
// live. filter_y_quads.comp's -DCENTRAL form (the same expression, so the same bits) keeps a
// window of M + 3 rows and M sums until its tap-quad loop ends: 35 vec4s a lane, which
// llvmpipe's 16 vector registers spill. Without -DBORDER every row a lane reads must lie inside
// the plane (the host dispatches the border row tiles separately with -DBORDER).
layout(local_size_x = 64) in;  // a vector: 8 columns of one row tile
// The input through a storage texel buffer (rgba32f): llvmpipe inlines imageLoad.
layout(rgba32f, binding = 0) readonly uniform imageBuffer srct;
layout(std430, binding = 1) writeonly buffer Dst { vec4 dst[]; };
// filter_y_quads.comp's push constants (r = 1, S = 1 unused); row tiles t0 + y < t1 of M rows.
layout(push_constant) uniform Push { uint W4; uint H; uint planes; int r; int S; uint border; uint t0; uint t1; } pc;

#ifdef BORDER
#include "border_map.glsl"
vec4 fetch(uint base, int y) {
  const int yr = border_map(y, int(pc.H));
  return yr < 0 ? vec4(0.0) : imageLoad(srct, int(base + uint(yr) * pc.W4));
}
#else
vec4 fetch(uint base, int y) { return imageLoad(srct, int(base + uint(y) * pc.W4)); }
#endif

void main() {
  const uint q = gl_GlobalInvocationID.x, tile = pc.t0 + gl_GlobalInvocationID.y, plane = gl_GlobalInvocationID.z;
  if (q >= pc.W4 || tile >= pc.t1 || plane >= pc.planes) return;
  const uint base = plane * pc.H * pc.W4 + q;
  const int y0 = int(tile) * M;
  vec4 a = fetch(base, y0 - 1), b = fetch(base, y0);
  // Unrolled, so the row moves below are renames.
  [[unroll]] for (int m = 0; m < M; ++m) {
    const vec4 c = fetch(base, y0 + m + 1);
#ifdef BORDER
    if (y0 + m < int(pc.H)) dst[base + uint(y0 + m) * pc.W4] = 0.5 * (c - a);
#else
    dst[base + uint(y0 + m) * pc.W4] = 0.5 * (c - a);
#endif
    a = b;
    b = c;
  }
}
