#version 450
#extension GL_GOOGLE_include_directive : require
// Adaptive average pooling with PyTorch's bins: rows [floor(o*H/OH), ceil((o+1)*H/OH)).
#include "hn_index.glsl"
#include "pool_push.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer X { float x[]; };
layout(std430, binding = 1) writeonly buffer Y { float y[]; };
void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  uint plane = i / (pc.OH * pc.OW), r = i % (pc.OH * pc.OW);
  uint oh = r / pc.OW, ow = r % pc.OW;
  uint h0 = oh * pc.H / pc.OH, h1 = ((oh + 1u) * pc.H + pc.OH - 1u) / pc.OH;
  uint w0 = ow * pc.W / pc.OW, w1 = ((ow + 1u) * pc.W + pc.OW - 1u) / pc.OW;
  uint xb = pc.in_off + plane * pc.H * pc.W;
  float s = 0.0;
  for (uint h = h0; h < h1; ++h)
    for (uint w = w0; w < w1; ++w) s += x[xb + h * pc.W + w];
  y[pc.out_off + i] = s / float((h1 - h0) * (w1 - w0));
}
