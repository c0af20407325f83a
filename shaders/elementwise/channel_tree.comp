#version 450
#extension GL_GOOGLE_include_directive : require
// o[p] = the 256 strand sums of plane p folded pairwise (t += t + 128, then + 64, ... + 1):
// the tree the one-workgroup-a-plane kernel ran in shared memory, here one invocation a plane
// on a private array, so the sums keep their bits.
#include "hn_index.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer P { float p[]; };
layout(std430, binding = 1) writeonly buffer O { float o[]; };
layout(push_constant) uniform Push { uint planes; } pc;
void main() {
  uint plane = hn_global_index();
  if (plane >= pc.planes) return;
  float a[256];
  for (uint t = 0u; t < 256u; ++t) a[t] = p[plane * 256u + t];
  for (uint stride = 128u; stride > 0u; stride >>= 1)
    for (uint t = 0u; t < stride; ++t) a[t] += a[t + stride];
  o[plane] = a[0];
}
