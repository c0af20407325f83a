#version 450
#extension GL_GOOGLE_include_directive : require
// Adaptive average pooling backward as a gather: input row h lies in the bins of outputs
// [floor(h*OH/H), ceil((h+1)*OH/H)); each is checked against its exact bin.
#include "hn_index.glsl"
#include "pool_push.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer DY { float dy[]; };
layout(std430, binding = 1) writeonly buffer DX { float dx[]; };
void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  uint plane = i / (pc.H * pc.W), r = i % (pc.H * pc.W);
  uint h = r / pc.W, w = r % pc.W;
  uint ob = pc.in_off + plane * pc.OH * pc.OW;
  uint oh0 = h * pc.OH / pc.H, oh1 = min(((h + 1u) * pc.OH + pc.H - 1u) / pc.H, pc.OH);
  uint ow0 = w * pc.OW / pc.W, ow1 = min(((w + 1u) * pc.OW + pc.W - 1u) / pc.W, pc.OW);
  float s = 0.0;
  for (uint oh = oh0; oh < oh1; ++oh) {
    uint a = oh * pc.H / pc.OH, b = ((oh + 1u) * pc.H + pc.OH - 1u) / pc.OH;
    if (h < a || h >= b) continue;
    for (uint ow = ow0; ow < ow1; ++ow) {
      uint c = ow * pc.W / pc.OW, d = ((ow + 1u) * pc.W + pc.OW - 1u) / pc.OW;
      if (w < c || w >= d) continue;
      s += dy[ob + oh * pc.OW + ow] / float((b - a) * (d - c));
    }
  }
  dx[pc.out_off + i] = s;
}
