#version 450
#extension GL_GOOGLE_include_directive : require
// torch.optim.RMSprop for one flat parameter buffer (see optim.hpp).
#include "hn_index.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) buffer P { float p[]; };
layout(std430, binding = 1) readonly buffer G { float g[]; };
layout(std430, binding = 2) buffer V { float square_avg[]; };
layout(std430, binding = 3) buffer M { float grad_avg[]; };  // used when centered
layout(std430, binding = 4) buffer B { float buf[]; };       // used when momentum > 0
layout(push_constant) uniform Push {
  uint count; float lr; float alpha; float eps; float weight_decay; float momentum; uint centered;
} pc;
void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  float w = p[i];
  float d = g[i];
  if (pc.weight_decay != 0.0) d = d + pc.weight_decay * w;
  float v = pc.alpha * square_avg[i] + (1.0 - pc.alpha) * d * d;
  square_avg[i] = v;
  float avg;
  if (pc.centered != 0) {
    float m = grad_avg[i];
    m = m + (1.0 - pc.alpha) * (d - m);  // lerp, as torch
    grad_avg[i] = m;
    avg = sqrt(v - m * m) + pc.eps;
  } else {
    avg = sqrt(v) + pc.eps;
  }
  if (pc.momentum > 0.0) {
    float b = pc.momentum * buf[i] + d / avg;
    buf[i] = b;
    p[i] = w - pc.lr * b;
  } else {
    p[i] = w - pc.lr * d / avg;
  }
}
