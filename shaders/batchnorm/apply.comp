#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// y = (x - mean[c]) * scale[c] + bias[c] over one element chunk (scale = weight * invstd).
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
layout(rgba32f, binding = 0) readonly uniform imageBuffer x_t;
#define XE(i) imageLoad(x_t, int(i))
#else
layout(std430, binding = 0) readonly buffer X { ELEM x[]; };
#define XE(i) x[i]
#endif
layout(std430, binding = 1) readonly buffer Mean { float mean[]; };
layout(std430, binding = 2) readonly buffer Scale { float scale[]; };
layout(std430, binding = 3) readonly buffer Bias { float bias[]; };
layout(std430, binding = 4) writeonly buffer Y { ELEM y[]; };
layout(push_constant) uniform Push { uint count, x_off, y_off, mean_off, bias_off, base, inner, channels; } pc;
void main() {
#if defined(PLANE_ROWS)
  // -DPLANE_ROWS: grid (64-vec4 run of a plane, channel, sample) for planes under 4096
  // floats, one vec4 a lane: the channel is the group's y, so no lane divides.
  const uint c = gl_WorkGroupID.y, p4 = pc.inner / 4u, j = gl_WorkGroupID.x * 64u + gl_LocalInvocationID.x;
  if (j >= p4) return;
  const uint i = (gl_WorkGroupID.z * pc.channels + c) * p4 + j;
  y[pc.y_off + i] = (XE(pc.x_off + i) - mean[pc.mean_off + c]) * scale[c] + bias[pc.bias_off + c];
#elif defined(PLANE_GRID)
  // Grid (4096-float block of a plane, channel, sample): the channel is the group's y, so no
  // lane divides at all (GROUP_CHANNEL's two divisions of a uniform value are still 8 scalar
  // divisions a SIMD vector on llvmpipe). Lane l takes vec4s l, l + 256, l + 512, l + 768 of
  // the block, as GROUP_CHANNEL: the same formula.
  const uint c = gl_WorkGroupID.y;
  const uint i0 = (gl_WorkGroupID.z * pc.channels + c) * (pc.inner / 4u) + gl_WorkGroupID.x * 1024u + gl_LocalInvocationID.x;
  const float m = mean[pc.mean_off + c], k = scale[c], b = bias[pc.bias_off + c];
  [[unroll]] for (uint r = 0u; r < 4u; ++r) {
    const uint i = i0 + 256u * r;
    y[pc.y_off + i] = (XE(pc.x_off + i) - m) * k + b;
  }
#elif defined(GROUP_CHANNEL)
  // Each group: 4 x 256 vec4s inside one channel (the host checks), lane l taking vec4s
  // l, l + 256, l + 512, l + 768 (neighbouring lanes still read neighbouring vec4s). The
  // channel's parameters are loaded once for the four, and no lane divides: the same formula.
  const uint g = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x, i0 = g * 1024u + gl_LocalInvocationID.x;
  if (i0 >= pc.count) return;
  const uint c = ((pc.base + g * 1024u * LANES) / pc.inner) % pc.channels;
  const float m = mean[pc.mean_off + c], k = scale[c], b = bias[pc.bias_off + c];
  [[unroll]] for (uint r = 0u; r < 4u; ++r) {
    const uint i = i0 + 256u * r;
    y[pc.y_off + i] = (XE(pc.x_off + i) - m) * k + b;
  }
#else
  uint i = hn_global_index();
  if (i >= pc.count) return;
  uint c = ((pc.base + i * LANES) / pc.inner) % pc.channels;
  y[pc.y_off + i] = (XE(pc.x_off + i) - mean[pc.mean_off + c]) * scale[c] + bias[pc.bias_off + c];
#endif
}
