#version 450
#extension GL_GOOGLE_include_directive : require
// Reference forward: one output element per invocation, direct loops. The simplest correct
// kernel, kept as the on-device oracle for the tiled paths.
#include "hn_index.glsl"
#include "conv_push.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer X { float x[]; };
layout(std430, binding = 1) readonly buffer Wt { float w[]; };
layout(std430, binding = 2) readonly buffer B { float bias[]; };
layout(std430, binding = 3) writeonly buffer Y { float y[]; };
void main() {
  uint i = hn_global_index();
  if (i >= pc.N * pc.K * pc.P * pc.Q) return;
  uint q = i % pc.Q, p = (i / pc.Q) % pc.P, k = (i / (pc.Q * pc.P)) % pc.K, n = i / (pc.Q * pc.P * pc.K);
  float acc = pc.has_bias != 0u ? bias[pc.off2 + k] : 0.0;
  for (uint c = 0; c < pc.C; ++c)
    for (uint r = 0; r < pc.R; ++r) {
      int h = int(p) * pc.sh - pc.ph + int(r) * pc.dh;
      if (h < 0 || h >= int(pc.H)) continue;
      for (uint s = 0; s < pc.S; ++s) {
        int ww = int(q) * pc.sw - pc.pw + int(s) * pc.dw;
        if (ww < 0 || ww >= int(pc.W)) continue;
        acc += x[pc.off0 + ((n * pc.C + c) * pc.H + uint(h)) * pc.W + uint(ww)] *
               w[pc.off1 + ((k * pc.C + c) * pc.R + r) * pc.S + s];
      }
    }
  y[pc.off3 + i] = acc;
}
