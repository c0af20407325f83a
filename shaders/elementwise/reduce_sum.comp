#version 450
#extension GL_GOOGLE_include_directive : require
// Block sums: workgroup g adds elements [g*4096, (g+1)*4096) of the chunk, 16 per lane in a
// fixed order and then a shared-memory tree, so the result is the same on every run.
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer X { float x[]; };
layout(std430, binding = 1) writeonly buffer O { float o[]; };
layout(push_constant) uniform Push { uint count, x_off, o_off, groups; } pc;
shared float part[256];
void main() {
  uint g = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
  if (g >= pc.groups) return;  // uniform per workgroup, so no barrier is skipped by some lanes
  uint t = gl_LocalInvocationID.x;
  uint begin = g * 4096u;
  float s = 0.0;
  for (uint k = 0; k < 16u; ++k) {
    uint idx = begin + k * 256u + t;
    if (idx < pc.count) s += x[pc.x_off + idx];
  }
  part[t] = s;
  barrier();
  for (uint stride = 128u; stride > 0u; stride >>= 1) {
    if (t < stride) part[t] += part[t + stride];
    barrier();
  }
  if (t == 0u) o[pc.o_off + g] = part[0];
}
