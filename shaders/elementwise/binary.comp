#version 450
#extension GL_GOOGLE_include_directive : require
// o = a (op) b, elementwise over one chunk; with -DBCAST, b is a per-channel [C] vector
// indexed by the channel of a's global element (base + i * LANES). With VEC4 (see
// hn_lanes.glsl) same-shape b is read as vec4s too; a per-channel b stays scalar.
#include "hn_index.glsl"
#include "hn_lanes.glsl"
layout(local_size_x = 256) in;
// -DTEXEL (with VEC4): the vec4 inputs through rgba32f storage texel views
// (ops/texel_input.hpp: llvmpipe inlines imageLoad), the same values.
#ifdef TEXEL
layout(rgba32f, binding = 0) readonly uniform imageBuffer a_t;
layout(rgba32f, binding = 1) readonly uniform imageBuffer b_t;
#define AE(i) imageLoad(a_t, int(i))
#define BE(i) imageLoad(b_t, int(i))
#else
layout(std430, binding = 0) readonly buffer A { ELEM a[]; };
#define AE(i) a[i]
#define BE(i) b[i]
#endif
#ifdef BCAST
layout(std430, binding = 1) readonly buffer B { float b[]; };
#elif !defined(TEXEL)
layout(std430, binding = 1) readonly buffer B { ELEM b[]; };
#endif
layout(std430, binding = 2) writeonly buffer O { ELEM o[]; };
layout(push_constant) uniform Push { uint count, a_off, b_off, o_off, base, inner, channels; } pc;
void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  ELEM x = AE(pc.a_off + i);
#ifdef BCAST
  float y = b[pc.b_off + ((pc.base + i * LANES) / pc.inner) % pc.channels];
#else
  ELEM y = BE(pc.b_off + i);
#endif
#if defined(OP_ADD)
  o[pc.o_off + i] = x + y;
#elif defined(OP_SUB)
  o[pc.o_off + i] = x - y;
#else
  o[pc.o_off + i] = x * y;
#endif
}
