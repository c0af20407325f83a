#version 450
#extension GL_GOOGLE_include_directive : require
// Reference grad-weight: one dw element per invocation sums over every image and output
// position in a fixed order, so it is deterministic without a split.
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
  for (uint n = 0; n < pc.N; ++n)
    for (uint p = 0; p < pc.P; ++p) {
      int h = int(p) * pc.sh - pc.ph + int(r) * pc.dh;
      if (h < 0 || h >= int(pc.H)) continue;
      for (uint q = 0; q < pc.Q; ++q) {
        int ww = int(q) * pc.sw - pc.pw + int(s) * pc.dw;
        if (ww < 0 || ww >= int(pc.W)) continue;
        acc += dy[pc.off0 + ((n * pc.K + k) * pc.P + p) * pc.Q + q] *
               x[pc.off1 + ((n * pc.C + c) * pc.H + uint(h)) * pc.W + uint(ww)];
      }
    }
  dw[pc.off2 + i] = acc;
}
