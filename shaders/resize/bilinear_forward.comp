#version 450
#extension GL_GOOGLE_include_directive : require
// Bilinear resize, one output element per lane, over a chunk of planes: x = output column,
// y = output row, z = plane, so no lane divides (llvmpipe scalarises integer division, and
// three of them per element cost more than the arithmetic).
#include "bilinear_common.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer X { float x[]; };
layout(std430, binding = 1) writeonly buffer Y { float y[]; };
void main() {
  uint ow = gl_GlobalInvocationID.x, oh = gl_GlobalInvocationID.y, plane = gl_GlobalInvocationID.z;
  if (ow >= pc.OW) return;
  uint i = (plane * pc.OH + oh) * pc.OW + ow;
  uint h0, h1, w0, w1;
  float a0, a1, b0, b1;
  source_taps(pc.rh, oh, pc.H, h0, h1, a0, a1);
  source_taps(pc.rw, ow, pc.W, w0, w1, b0, b1);
  uint xb = pc.in_off + plane * pc.H * pc.W;
  float top = b0 * x[xb + h0 * pc.W + w0] + b1 * x[xb + h0 * pc.W + w1];
  float bot = b0 * x[xb + h1 * pc.W + w0] + b1 * x[xb + h1 * pc.W + w1];
  y[pc.out_off + i] = a0 * top + a1 * bot;
}
