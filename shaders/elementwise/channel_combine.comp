#version 450
#extension GL_GOOGLE_include_directive : require
// o[c] = scale * sum_k p[k * C + c]: joins the per-chunk partial sums of channel_reduce in
// chunk order (deterministic) and scales them (1/count for means).
#include "hn_index.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer P { float p[]; };
layout(std430, binding = 1) writeonly buffer O { float o[]; };
layout(push_constant) uniform Push { uint channels, chunks, o_off; float scale; } pc;
void main() {
  uint c = hn_global_index();
  if (c >= pc.channels) return;
  float s = 0.0;
  for (uint k = 0; k < pc.chunks; ++k) s += p[k * pc.channels + c];
  o[pc.o_off + c] = s * pc.scale;
}
