#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// ReLU, LeakyReLU and PReLU, forward (o = f(x)) and backward to the input (o = f'(x) * dy),
// over one element chunk. PReLU reads its slope from w[0] (shared) or w[channel].
// PyTorch: relu' and leaky' use x > 0; prelu(x) = x > 0 ? x : w * x. With VEC4, `count`
// and the big offsets are in vec4s and a per-channel lane never straddles two channels.
#include "hn_index.glsl"
#include "hn_lanes.glsl"
layout(local_size_x = 256) in;
// -DTEXEL (with VEC4): x, dy and PReLU's w through storage texel views (rgba32f, r32f for w;
// ops/texel_input.hpp: llvmpipe inlines imageLoad), the same values, so the same bits.
#ifdef TEXEL
layout(rgba32f, binding = 0) readonly uniform imageBuffer x_t;
#define XE(i) imageLoad(x_t, int(i))
#else
layout(std430, binding = 0) readonly buffer X { ELEM x[]; };
#define XE(i) x[i]
#endif
#if defined(BACKWARD)
#ifdef TEXEL
layout(rgba32f, binding = 1) readonly uniform imageBuffer dy_t;
#define DYE(i) imageLoad(dy_t, int(i))
#else
layout(std430, binding = 1) readonly buffer DY { ELEM dy[]; };
#define DYE(i) dy[i]
#endif
#define NEXT_BINDING 2
#else
#define NEXT_BINDING 1
#endif
#if defined(PRELU)
#ifdef TEXEL
layout(r32f, binding = NEXT_BINDING) readonly uniform imageBuffer w_t;
#define WE(i) imageLoad(w_t, int(i)).x
#else
layout(std430, binding = NEXT_BINDING) readonly buffer W { float w[]; };
#define WE(i) w[i]
#endif
layout(std430, binding = NEXT_BINDING + 1) writeonly buffer O { ELEM o[]; };
#else
layout(std430, binding = NEXT_BINDING) writeonly buffer O { ELEM o[]; };
#endif
layout(push_constant) uniform Push {
  uint count, x_off, dy_off, w_off, o_off, base, inner, channels, per_channel;
  float slope;
} pc;
#if defined(PRELU) || defined(LEAKY)
void apply(uint i, float a) {
#else
void apply(uint i) {
#endif
  ELEM v = XE(pc.x_off + i);
#if defined(BACKWARD)
  ELEM g = DYE(pc.dy_off + i);
#else
  ELEM g = v;
#endif
#if defined(PRELU) || defined(LEAKY)
  o[pc.o_off + i] = mix(g * a, g, POSITIVE(v));
#else
  o[pc.o_off + i] = mix(ELEM(0.0), g, POSITIVE(v));  // not g * 0: relu(-inf) is 0
#endif
}

void main() {
#if defined(PRELU) && defined(PLANE_GRID)
  // -DPLANE_GRID (per-channel PReLU, VEC4): grid (4096-float block of a plane, channel,
  // sample), the channel the group's y, so no lane divides (ops/sample_grid.hpp); lane l
  // takes vec4s l, l + 256, l + 512, l + 768 of the block: the same formula.
  const uint c = gl_WorkGroupID.y;
  const uint i0 = (gl_WorkGroupID.z * pc.channels + c) * (pc.inner / 4u) + gl_WorkGroupID.x * 1024u + gl_LocalInvocationID.x;
  const float a = WE(pc.w_off + c);
  [[unroll]] for (uint r = 0u; r < 4u; ++r) apply(i0 + 256u * r, a);
#else
  uint i = hn_global_index();
  if (i >= pc.count) return;
#if defined(PRELU)
  uint c = pc.per_channel != 0u ? ((pc.base + i * LANES) / pc.inner) % pc.channels : 0u;
  apply(i, WE(pc.w_off + c));
#elif defined(LEAKY)
  apply(i, pc.slope);
#else
  apply(i);
#endif
#endif
}
