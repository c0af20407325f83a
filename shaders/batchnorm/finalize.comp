#version 450
#extension GL_GOOGLE_include_directive : require
// Per channel: invstd = 1 / sqrt(var + eps) and scale = weight * invstd. In training
// (UPDATE) also the running statistics, in place, with the unbiased variance as PyTorch does:
// running = (1 - momentum) * running + momentum * batch.
#include "hn_index.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Var { float var[]; };
layout(std430, binding = 1) readonly buffer W { float w[]; };
layout(std430, binding = 2) writeonly buffer Invstd { float invstd[]; };
layout(std430, binding = 3) writeonly buffer Scale { float scale[]; };
#ifdef UPDATE
layout(std430, binding = 4) readonly buffer Mean { float mean[]; };
layout(std430, binding = 5) buffer RunMean { float run_mean[]; };
layout(std430, binding = 6) buffer RunVar { float run_var[]; };
#endif
layout(push_constant) uniform Push {
  uint channels, mean_off, var_off, w_off, rm_off, rv_off;
  float eps, momentum, unbias;
} pc;
void main() {
  uint c = hn_global_index();
  if (c >= pc.channels) return;
  float v = var[pc.var_off + c];
  float is = 1.0 / sqrt(v + pc.eps);
  invstd[c] = is;
  scale[c] = w[pc.w_off + c] * is;
#ifdef UPDATE
  float m = mean[pc.mean_off + c];
  run_mean[pc.rm_off + c] = (1.0 - pc.momentum) * run_mean[pc.rm_off + c] + pc.momentum * m;
  run_var[pc.rv_off + c] = (1.0 - pc.momentum) * run_var[pc.rv_off + c] + pc.momentum * (v * pc.unbias);
#endif
}
