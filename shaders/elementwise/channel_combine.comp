#version 450
#extension GL_GOOGLE_include_directive : require
// o[c] = scale * sum_n p[n * C + c]: joins the per-plane partial sums of channel_reduce in
// sample order (deterministic) and scales them (1/count for means).
#include "hn_index.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer P { float p[]; };
layout(std430, binding = 1) writeonly buffer O { float o[]; };
layout(push_constant) uniform Push { uint channels, samples, o_off; float scale; } pc;
void main() {
  uint c = hn_global_index();
  if (c >= pc.channels) return;
  float s = 0.0;
  for (uint n = 0; n < pc.samples; ++n) s += p[n * pc.channels + c];
  o[pc.o_off + c] = s * pc.scale;
}
