#version 450
#extension GL_GOOGLE_include_directive : require
// Weights for cpu_direct, in blocks of TM = 4*cols output channels (one block per
// workgroup row, so a workgroup reads its weights in order, never striding across pages):
// dst[blk][row][m % TM] with row = ((c/4)*R*S + r*S + s)*4 + c%4 (c a source channel: the
// kernel walks 4 channels at a time through all taps), zero past K, and a last row of
// biases (or zeros). Here C, K are the weight's own channels, R x S its taps. Forward:
// source c, output k, dst = w[k][c][r][s]. Grad-input (flags & 2, stride 1): source k,
// output c, taps flipped, dst = w[k][c][R-1-r][S-1-s].
#include "hn_index.glsl"
#include "tap_push.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Wt { float w[]; };
layout(std430, binding = 1) readonly buffer B { float bias[]; };
layout(std430, binding = 2) writeonly buffer Dst { float dst[]; };
void main() {
  uint i = hn_global_index();
  uint tm = pc.cols * 4u, rs = pc.R * pc.S, rows = rs * pc.Cp;
  bool dgrad_ = (pc.flags & 2u) != 0u;
  uint nblk = ((dgrad_ ? pc.C : pc.K) + tm - 1u) / tm;
  if (i >= nblk * (rows + 1u) * tm) return;
  uint m = (i / (tm * (rows + 1u))) * tm + i % tm, row = (i / tm) % (rows + 1u);
  bool dgrad = (pc.flags & 2u) != 0u;
  uint nsrc = dgrad ? pc.K : pc.C, nout = dgrad ? pc.C : pc.K;
  float v = 0.0;
  if (m < nout) {
    if (row == rows) {
      v = (pc.flags & 1u) != 0u ? bias[pc.off1 + m] : 0.0;
    } else {
      uint tap = (row / 4u) % rs, c = row / (4u * rs) * 4u + row % 4u;
      if (c < nsrc) {
        uint t = dgrad ? rs - 1u - tap : tap;
        uint k = dgrad ? c : m, ch = dgrad ? m : c;
        v = w[pc.off0 + (k * pc.C + ch) * rs + t];
      }
    }
  }
  dst[pc.off2 + i] = v;
}
