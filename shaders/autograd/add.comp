#version 450
#extension GL_GOOGLE_include_directive : require
// c = a + b over `count` floats: gradient accumulation.
#include "hn_index.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer A { float a[]; };
layout(std430, binding = 1) readonly buffer B { float b[]; };
layout(std430, binding = 2) writeonly buffer C { float c[]; };
layout(push_constant) uniform Push { uint count; } pc;
void main() {
  uint i = hn_global_index();
  if (i < pc.count) c[i] = a[i] + b[i];
}
