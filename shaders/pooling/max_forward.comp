#version 450
#extension GL_GOOGLE_include_directive : require
// Max pooling, one output element per lane. Padding acts as -inf (padded taps are skipped);
// the index is the flat h*W+w position in the input plane, as PyTorch returns. The update rule
// is PyTorch CPU's (val > max || isnan(val)), so ties keep the first maximum.
#include "hn_index.glsl"
#include "pool_push.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer X { float x[]; };
layout(std430, binding = 1) writeonly buffer Y { float y[]; };
layout(std430, binding = 2) writeonly buffer I { int idx[]; };
void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  uint plane = i / (pc.OH * pc.OW), r = i % (pc.OH * pc.OW);
  int oh = int(r / pc.OW), ow = int(r % pc.OW);
  uint xb = pc.in_off + plane * pc.H * pc.W;
  int h0 = oh * int(pc.sh) - int(pc.ph), w0 = ow * int(pc.sw) - int(pc.pw);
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
