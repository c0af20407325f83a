#version 450
#extension GL_GOOGLE_include_directive : require
// Reorders weights for the CPU-device tile kernel: dst[row][col] with `cols` (a multiple of
// 8) per row so a kernel reads 4 output channels of one tap as one vec4, and a last row of
// biases (or zeros) so accumulators start from it. The forward uses row = (c, r, s),
// col = k; grad-input (DGRAD) row = (k, r, s), col = c. Padding columns are zero.
#include "hn_index.glsl"
#include "conv_push.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Wt { float w[]; };
layout(std430, binding = 1) readonly buffer B { float bias[]; };
layout(std430, binding = 2) writeonly buffer Dst { float dst[]; };
void main() {
  uint i = hn_global_index();
#ifdef DGRAD
  uint rows = pc.K * pc.R * pc.S, ncol = pc.C;
#else
  uint rows = pc.C * pc.R * pc.S, ncol = pc.K;
#endif
  if (i >= (rows + 1u) * pc.cols) return;
  uint row = i / pc.cols, col = i % pc.cols, rs = pc.R * pc.S;
  float v = 0.0;
  if (col < ncol) {
    if (row == rows) {
      v = pc.has_bias != 0u ? bias[pc.off1 + col] : 0.0;
    } else {
#ifdef DGRAD
      v = w[pc.off0 + ((row / rs) * pc.C + col) * rs + row % rs];
#else
      v = w[pc.off0 + col * pc.C * rs + row];
#endif
    }
  }
  dst[i] = v;
}
