#version 450
#extension GL_GOOGLE_include_directive : require
// Reference grad-weight: one dw element per invocation sums the output rows (n, p) of split
// z, [z*split_rows, (z+1)*split_rows), in a fixed order into partial slice z (kept short
// for llvmpipe's loop limit; reduce_splits adds the slices in order).
#include "hn_index.glsl"
#include "conv_push.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer DY { float dy[]; };
layout(std430, binding = 1) readonly buffer X { float x[]; };
layout(std430, binding = 2) writeonly buffer DW { float dw[]; };
void main() {
  uint i = hn_global_index();
  if (i >= pc.K * pc.C * pc.R * pc.S) return;
  uint s = i % pc.S, r = (i / pc.S) % pc.R, c = (i / (pc.S * pc.R)) % pc.C, k = i / (pc.S * pc.R * pc.C);
  float acc = 0.0;
  uint row_end = min((gl_WorkGroupID.z + 1u) * pc.split_rows, pc.N * pc.P);
  for (uint row = gl_WorkGroupID.z * pc.split_rows; row < row_end; ++row) {
    uint n = row / pc.P, p = row % pc.P;
    int h = int(p) * pc.sh - pc.ph + int(r) * pc.dh;
    if (h < 0 || h >= int(pc.H)) continue;
    for (uint q = 0; q < pc.Q; ++q) {
      int ww = int(q) * pc.sw - pc.pw + int(s) * pc.dw;
      if (ww < 0 || ww >= int(pc.W)) continue;
      acc += dy[pc.off0 + ((n * pc.K + k) * pc.P + p) * pc.Q + q] *
             x[pc.off1 + ((n * pc.C + c) * pc.H + uint(h)) * pc.W + uint(ww)];
    }
  }
  dw[pc.off2 + gl_WorkGroupID.z * pc.K * pc.C * pc.R * pc.S + i] = acc;
}
