#version 450
#extension GL_GOOGLE_include_directive : require
// dst[g] = the 256 strand sums of group g (reduce_flat_strands) folded pairwise (t += t + 128,
// then + 64, ... + 1), times `scale`: the shared-memory tree of the earlier one-workgroup-a-
// group kernel, one invocation a group on a private array, so the same bits (part is read
// as vec4s: one per-lane load for four strands).
#include "hn_index.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Part { vec4 part[]; };
layout(std430, binding = 1) writeonly buffer Dst { float dst[]; };
layout(push_constant) uniform Push { uint count; uint square; float scale; } pc;  // count: groups
void main() {
  uint g = hn_global_index();
  if (g >= pc.count) return;
  float a[256];
  for (uint t = 0u; t < 64u; ++t) {
    vec4 v = part[g * 64u + t];
    a[4u * t] = v.x, a[4u * t + 1u] = v.y, a[4u * t + 2u] = v.z, a[4u * t + 3u] = v.w;
  }
  for (uint stride = 128u; stride > 0u; stride >>= 1)
    for (uint t = 0u; t < stride; ++t) a[t] += a[t + stride];
  dst[g] = a[0] * pc.scale;
}
