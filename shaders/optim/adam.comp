#version 450
#extension GL_GOOGLE_include_directive : require
// torch.optim.Adam / AdamW for one flat parameter buffer (see optim.hpp). The host passes
// step_size = lr / (1 - beta1^t) and bc2_sqrt = sqrt(1 - beta2^t), computed in double.
#include "hn_index.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) buffer P { float p[]; };
layout(std430, binding = 1) readonly buffer G { float g[]; };
layout(std430, binding = 2) buffer M { float exp_avg[]; };
layout(std430, binding = 3) buffer V { float exp_avg_sq[]; };
layout(std430, binding = 4) buffer X { float max_exp_avg_sq[]; };  // used with amsgrad
layout(push_constant) uniform Push {
  uint count; float lr; float beta1; float beta2; float eps; float weight_decay;
  float step_size; float bc2_sqrt; uint amsgrad; uint decoupled;
} pc;
void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  float w = p[i];
  float d = g[i];
  if (pc.weight_decay != 0.0) {
    if (pc.decoupled != 0) w = w * (1.0 - pc.lr * pc.weight_decay);
    else d = d + pc.weight_decay * w;
  }
  float m = exp_avg[i];
  m = m + (1.0 - pc.beta1) * (d - m);  // lerp, as torch
  float v = pc.beta2 * exp_avg_sq[i] + (1.0 - pc.beta2) * d * d;
  exp_avg[i] = m;
  exp_avg_sq[i] = v;
  if (pc.amsgrad != 0) {
    v = max(max_exp_avg_sq[i], v);
    max_exp_avg_sq[i] = v;
  }
  float denom = sqrt(v) / pc.bc2_sqrt + pc.eps;
  p[i] = w - pc.step_size * m / denom;
}
