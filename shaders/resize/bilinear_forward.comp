#version 450
#extension GL_GOOGLE_include_directive : require
// Bilinear resize, one output element per lane, over a chunk of planes.
#include "hn_index.glsl"
#include "bilinear_common.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer X { float x[]; };
layout(std430, binding = 1) writeonly buffer Y { float y[]; };
void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  uint plane = i / (pc.OH * pc.OW), r = i % (pc.OH * pc.OW);
  uint h0, h1, w0, w1;
  float a0, a1, b0, b1;
  source_taps(pc.rh, r / pc.OW, pc.H, h0, h1, a0, a1);
  source_taps(pc.rw, r % pc.OW, pc.W, w0, w1, b0, b1);
  uint xb = pc.in_off + plane * pc.H * pc.W;
  float top = b0 * x[xb + h0 * pc.W + w0] + b1 * x[xb + h0 * pc.W + w1];
  float bot = b0 * x[xb + h1 * pc.W + w0] + b1 * x[xb + h1 * pc.W + w1];
  y[pc.out_off + i] = a0 * top + a1 * bot;
}
