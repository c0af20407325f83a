#version 450
#extension GL_GOOGLE_include_directive : require
// Reference grad-input: one dx element per invocation gathers every (k, r, s) whose output
// position lands on it (no atomics).
#include "hn_index.glsl"
#include "conv_push.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer DY { float dy[]; };
layout(std430, binding = 1) readonly buffer Wt { float w[]; };
layout(std430, binding = 2) writeonly buffer DX { float dx[]; };
void main() {
  uint i = hn_global_index();
  if (i >= pc.N * pc.C * pc.H * pc.W) return;
  uint ww = i % pc.W, h = (i / pc.W) % pc.H, c = (i / (pc.W * pc.H)) % pc.C, n = i / (pc.W * pc.H * pc.C);
  float acc = 0.0;
  for (uint k = 0; k < pc.K; ++k)
    for (uint r = 0; r < pc.R; ++r) {
      int pn = int(h) + pc.ph - int(r) * pc.dh;  // = p * stride when (r) hits this row
      if (pn < 0 || pn % pc.sh != 0 || pn / pc.sh >= int(pc.P)) continue;
      for (uint s = 0; s < pc.S; ++s) {
        int qn = int(ww) + pc.pw - int(s) * pc.dw;
        if (qn < 0 || qn % pc.sw != 0 || qn / pc.sw >= int(pc.Q)) continue;
        acc += dy[pc.off0 + ((n * pc.K + k) * pc.P + uint(pn / pc.sh)) * pc.Q + uint(qn / pc.sw)] *
               w[pc.off1 + ((k * pc.C + c) * pc.R + r) * pc.S + s];
      }
    }
  dx[pc.off2 + i] = acc;
}
