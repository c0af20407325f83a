#version 450
#extension GL_GOOGLE_include_directive : require
// Max pooling, one output element per lane over a column/row/plane grid (x = output column,
// y = output row, z = plane): no lane divides (llvmpipe scalarises integer division) and the
// row taps are the same for the whole group. Padding acts as -inf (padded taps are skipped);
// the index is the flat h*W+w position in the input plane, as PyTorch returns. The update rule
// is PyTorch CPU's (val > max || isnan(val)), so ties keep the first maximum.
#include "pool_push.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer X { float x[]; };
layout(std430, binding = 1) writeonly buffer Y { float y[]; };
layout(std430, binding = 2) writeonly buffer I { int idx[]; };
void main() {
  uint ow = gl_GlobalInvocationID.x, oh = gl_GlobalInvocationID.y, plane = gl_GlobalInvocationID.z;
  if (ow >= pc.OW) return;
  uint i = (plane * pc.OH + oh) * pc.OW + ow;
  uint xb = pc.in_off + plane * pc.H * pc.W;
  int h0 = int(oh * pc.sh) - int(pc.ph), w0 = int(ow * pc.sw) - int(pc.pw);
  float best = uintBitsToFloat(0xff800000u);  // -inf
  int bi = -1;
  for (int a = 0; a < int(pc.kh); ++a) {
    int ih = h0 + a * int(pc.dh);
    if (ih < 0 || ih >= int(pc.H)) continue;
    for (int b = 0; b < int(pc.kw); ++b) {
      int iw = w0 + b * int(pc.dw);
      if (iw < 0 || iw >= int(pc.W)) continue;
      float v = x[xb + uint(ih) * pc.W + uint(iw)];
      if (bi < 0 || v > best || isnan(v)) {
        best = v;
        bi = ih * int(pc.W) + iw;
      }
    }
  }
  y[pc.out_off + i] = best;
  idx[pc.idx_off + i] = bi;
}
