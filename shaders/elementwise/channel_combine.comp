#version 450
#extension GL_GOOGLE_include_directive : require
// o[c] = scale * sum_n sum_s p[(n * C + c) * segments + s]: joins the partial sums of
// channel_reduce in sample-then-strand order (deterministic) and scales them (1/count for
// means).
#include "hn_index.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer P { float p[]; };
layout(std430, binding = 1) writeonly buffer O { float o[]; };
layout(push_constant) uniform Push { uint channels, samples, segments, o_off; float scale; } pc;
void main() {
  uint c = hn_global_index();
  if (c >= pc.channels) return;
  float s = 0.0;
  for (uint n = 0; n < pc.samples; ++n) {
    uint base = (n * pc.channels + c) * pc.segments;
    for (uint k = 0; k < pc.segments; ++k) s += p[base + k];
  }
  o[pc.o_off + c] = s * pc.scale;
}
