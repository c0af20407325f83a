#version 450
#extension GL_GOOGLE_include_directive : require
// torch.optim.SGD for one flat parameter buffer (see optim.hpp).
#include "hn_index.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) buffer P { float p[]; };
layout(std430, binding = 1) readonly buffer G { float g[]; };
layout(std430, binding = 2) buffer B { float buf[]; };  // unused without momentum
layout(push_constant) uniform Push {
  uint count; float lr; float momentum; float dampening; float weight_decay; uint nesterov; uint first;
} pc;
void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  float w = p[i];
  float d = g[i];
  if (pc.weight_decay != 0.0) d = d + pc.weight_decay * w;
  if (pc.momentum != 0.0) {
    float b = pc.first != 0 ? d : pc.momentum * buf[i] + (1.0 - pc.dampening) * d;
    buf[i] = b;
    d = pc.nesterov != 0 ? d + pc.momentum * b : b;
  }
  p[i] = w - pc.lr * d;
}
