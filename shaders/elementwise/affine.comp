#version 450
#extension GL_GOOGLE_include_directive : require
// o = x * scale + shift with scalar scale and shift: scale-by-scalar (shift 0) and add-scalar
// (scale 1) are both exact in float this way. VEC4: four floats a lane (hn_lanes.glsl).
#include "hn_index.glsl"
#include "hn_lanes.glsl"
layout(local_size_x = 256) in;
// -DTEXEL (with VEC4): the vec4 inputs through rgba32f storage texel views
// (ops/texel_input.hpp: llvmpipe inlines imageLoad), the same values.
#ifdef TEXEL
layout(rgba32f, binding = 0) readonly uniform imageBuffer x_t;
#define XE(i) imageLoad(x_t, int(i))
#else
layout(std430, binding = 0) readonly buffer X { ELEM x[]; };
#define XE(i) x[i]
#endif
layout(std430, binding = 1) writeonly buffer O { ELEM o[]; };
layout(push_constant) uniform Push { uint count, x_off, o_off; float scale, shift; } pc;
void main() {
  uint i = hn_global_index();
  if (i < pc.count) o[pc.o_off + i] = XE(pc.x_off + i) * pc.scale + pc.shift;
}
