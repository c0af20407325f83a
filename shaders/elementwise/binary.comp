#version 450
#extension GL_GOOGLE_include_directive : require
// o = a (op) b, elementwise over one chunk; with -DBCAST, b is a per-channel [C] vector
// indexed by the channel of a's global element (base + i * LANES). With VEC4 (see
// hn_lanes.glsl) same-shape b is read as vec4s too; a per-channel b stays scalar.
#include "hn_index.glsl"
#include "hn_lanes.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer A { ELEM a[]; };
#ifdef BCAST
layout(std430, binding = 1) readonly buffer B { float b[]; };
#else
layout(std430, binding = 1) readonly buffer B { ELEM b[]; };
#endif
layout(std430, binding = 2) writeonly buffer O { ELEM o[]; };
layout(push_constant) uniform Push { uint count, a_off, b_off, o_off, base, inner, channels; } pc;
void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  ELEM x = a[pc.a_off + i];
#ifdef BCAST
  float y = b[pc.b_off + ((pc.base + i * LANES) / pc.inner) % pc.channels];
#else
  ELEM y = b[pc.b_off + i];
#endif
#if defined(OP_ADD)
  o[pc.o_off + i] = x + y;
#elif defined(OP_SUB)
  o[pc.o_off + i] = x - y;
#else
  o[pc.o_off + i] = x * y;
#endif
}
