#version 450
#extension GL_GOOGLE_include_directive : require
// data[i] += value, in place: the dependent-chain test and the dispatch-overhead bench.
#include "hn_index.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) buffer Data { uint data[]; };
layout(push_constant) uniform Push { uint count; uint value; } pc;
void main() {
  uint i = hn_global_index();
  if (i < pc.count) data[i] += pc.value;
}
