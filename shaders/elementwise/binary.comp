#version 450
#extension GL_GOOGLE_include_directive : require
// o = a (op) b, elementwise over one chunk; with -DBCAST, b is a per-channel [C] vector
// indexed by the channel of a's global element (base + i).
#include "hn_index.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer A { float a[]; };
layout(std430, binding = 1) readonly buffer B { float b[]; };
layout(std430, binding = 2) writeonly buffer O { float o[]; };
layout(push_constant) uniform Push { uint count, a_off, b_off, o_off, base, inner, channels; } pc;
void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
#ifdef BCAST
  uint j = ((pc.base + i) / pc.inner) % pc.channels;
#else
  uint j = i;
#endif
  float x = a[pc.a_off + i], y = b[pc.b_off + j];
#if defined(OP_ADD)
  o[pc.o_off + i] = x + y;
#elif defined(OP_SUB)
  o[pc.o_off + i] = x - y;
#else
  o[pc.o_off + i] = x * y;
#endif
}
