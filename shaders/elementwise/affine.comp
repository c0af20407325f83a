#version 450
#extension GL_GOOGLE_include_directive : require
// o = x * scale + shift with scalar scale and shift: scale-by-scalar (shift 0) and add-scalar
// (scale 1) are both exact in float this way. VEC4: four floats a lane (hn_lanes.glsl).
#include "hn_index.glsl"
#include "hn_lanes.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer X { ELEM x[]; };
layout(std430, binding = 1) writeonly buffer O { ELEM o[]; };
layout(push_constant) uniform Push { uint count, x_off, o_off; float scale, shift; } pc;
void main() {
  uint i = hn_global_index();
  if (i < pc.count) o[pc.o_off + i] = x[pc.x_off + i] * pc.scale + pc.shift;
}
