#version 450
#extension GL_GOOGLE_include_directive : require
// One level of the deterministic sum tree: each workgroup folds WG * ITEMS consecutive
// elements (strided per lane, then a shared-memory tree) into dst[group]. The host repeats
// levels until one value is left; `square` is set on the first level, `scale` on the last.
#include "hn_index.glsl"
#define WG 256
#define ITEMS 8
layout(local_size_x = WG) in;
layout(std430, binding = 0) readonly buffer Src { float src[]; };
layout(std430, binding = 1) writeonly buffer Dst { float dst[]; };
layout(push_constant) uniform Push { uint count; uint square; float scale; } pc;
shared float part[WG];
void main() {
  uint group = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
  uint base = group * (WG * ITEMS);
  if (base >= pc.count) return;  // uniform per group: groups past the end from x/y folding
  uint lid = gl_LocalInvocationID.x;
  float acc = 0.0;
  for (uint k = 0; k < ITEMS; ++k) {
    uint i = base + k * WG + lid;
    if (i < pc.count) {
      float v = src[i];
      acc += pc.square != 0 ? v * v : v;
    }
  }
  part[lid] = acc;
  barrier();
  for (uint s = WG / 2; s > 0; s >>= 1) {
    if (lid < s) part[lid] += part[lid + s];
    barrier();
  }
  if (lid == 0) dst[group] = part[0] * pc.scale;
}
