#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// dx = k1 * (dy - mean_dy - (x - mean) * k2) per element chunk; coef[c] = (k1, mean_dy, k2, 0).
// VEC4: four floats of one channel a lane (hn_lanes.glsl); GROUP_CHANNEL: see below.
#include "hn_index.glsl"
#include "hn_lanes.glsl"
#ifdef PLANE_ROWS
layout(local_size_x = 64) in;
#else
layout(local_size_x = 256) in;
#endif
// -DTEXEL (with VEC4): the vec4 inputs through rgba32f storage texel views
// (ops/texel_input.hpp: llvmpipe inlines imageLoad), the same values.
#ifdef TEXEL
layout(rgba32f, binding = 0) readonly uniform imageBuffer dy_t;
layout(rgba32f, binding = 1) readonly uniform imageBuffer x_t;
#define DYE(i) imageLoad(dy_t, int(i))
#define XE(i) imageLoad(x_t, int(i))
#else
layout(std430, binding = 0) readonly buffer DY { ELEM dy[]; };
layout(std430, binding = 1) readonly buffer X { ELEM x[]; };
#define DYE(i) dy[i]
#define XE(i) x[i]
#endif
layout(std430, binding = 2) readonly buffer Mean { float mean[]; };
layout(std430, binding = 3) readonly buffer Coef { vec4 coef[]; };
layout(std430, binding = 4) writeonly buffer DX { ELEM dx[]; };
layout(push_constant) uniform Push { uint count, dy_off, x_off, dx_off, mean_off, base, inner, channels; } pc;
void main() {
#if defined(PLANE_ROWS)
  // As apply.comp's PLANE_ROWS.
  const uint c = gl_WorkGroupID.y, p4 = pc.inner / 4u, j = gl_WorkGroupID.x * 64u + gl_LocalInvocationID.x;
  if (j >= p4) return;
  const uint i = (gl_WorkGroupID.z * pc.channels + c) * p4 + j;
  const vec4 k = coef[c];
  dx[pc.dx_off + i] = k.x * (DYE(pc.dy_off + i) - k.y - (XE(pc.x_off + i) - mean[pc.mean_off + c]) * k.z);
#elif defined(PLANE_GRID)
  // As apply.comp's PLANE_GRID: grid (block of a plane, channel, sample), no division.
  const uint c = gl_WorkGroupID.y;
  const uint i0 = (gl_WorkGroupID.z * pc.channels + c) * (pc.inner / 4u) + gl_WorkGroupID.x * 1024u + gl_LocalInvocationID.x;
  const vec4 k = coef[c];
  const float m = mean[pc.mean_off + c];
  [[unroll]] for (uint r = 0u; r < 4u; ++r) {
    const uint i = i0 + 256u * r;
    dx[pc.dx_off + i] = k.x * (DYE(pc.dy_off + i) - k.y - (XE(pc.x_off + i) - m) * k.z);
  }
#elif defined(GROUP_CHANNEL)
  // As apply.comp's GROUP_CHANNEL: four vec4s a lane, 256 apart, of the group's channel.
  const uint g = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x, i0 = g * 1024u + gl_LocalInvocationID.x;
  if (i0 >= pc.count) return;
  const uint c = ((pc.base + g * 1024u * LANES) / pc.inner) % pc.channels;
  const vec4 k = coef[c];
  const float m = mean[pc.mean_off + c];
  [[unroll]] for (uint r = 0u; r < 4u; ++r) {
    const uint i = i0 + 256u * r;
    dx[pc.dx_off + i] = k.x * (DYE(pc.dy_off + i) - k.y - (XE(pc.x_off + i) - m) * k.z);
  }
#else
  uint i = hn_global_index();
  if (i >= pc.count) return;
  uint c = ((pc.base + i * LANES) / pc.inner) % pc.channels;
  vec4 k = coef[c];
  dx[pc.dx_off + i] = k.x * (DYE(pc.dy_off + i) - k.y - (XE(pc.x_off + i) - mean[pc.mean_off + c]) * k.z);
#endif
}
