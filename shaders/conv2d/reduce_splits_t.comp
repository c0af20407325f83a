#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// reduce_splits_vec.comp for slices laid out [column][row] (count = rows * cols floats, rows
// = pc.K % 4 == 0, off0 % 4 == 0): lane i sums vec4 i of every slice in split order (the same
// sums in the same order as reduce_splits) and writes its four rows of one column to dst's
// [row][column] layout. Grad-weight writes these when its columns are not whole vec4s (the
// stem: C*R*S = 147), so its stores can be vec4s of rows.
#include "hn_index.glsl"
#include "conv_push.glsl"
layout(local_size_x = 64) in;
layout(rgba32f, binding = 0) readonly uniform imageBuffer part;
#ifdef ACCUMULATE
layout(std430, binding = 1) buffer Dst { float dst[]; };
#else
layout(std430, binding = 1) writeonly buffer Dst { float dst[]; };
#endif
void main() {
  const uint i = hn_global_index(), count4 = pc.count / 4u, rows4 = pc.K / 4u;
  if (i >= count4) return;
  vec4 acc = vec4(0.0);
  int at = int(pc.off0 / 4u + i);
  for (uint s = 0; s < pc.splits; ++s, at += int(count4)) acc += imageLoad(part, at);
  const uint col = i / rows4, row = (i - col * rows4) * 4u;
  [[unroll]] for (uint e = 0; e < 4u; e++) {
#ifdef ACCUMULATE
    dst[pc.off1 + (row + e) * pc.cols + col] += acc[e];
#else
    dst[pc.off1 + (row + e) * pc.cols + col] = acc[e];
#endif
  }
}
