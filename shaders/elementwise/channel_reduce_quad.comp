#version 450
#extension GL_GOOGLE_include_directive : require
// channel_reduce.comp's strand sums, four strands a lane (CPU devices, inner % 4 == 0, windows
// on whole vec4s): lane (plane g, u < 64) owns strands 4u .. 4u + 3 and reads positions
// 4u + 256k .. 4u + 256k + 3 as one rgba32f texel a step, so component e sums positions
// 4u + e, 4u + e + 256, ... in order: strand 4u + e's sum, so channel_tree gets the same bits.
// llvmpipe loads a vec4 texel for 8 lanes in about what an r32f one costs, and the loop's
// counting and bounds checks are paid once for four floats. Variants as channel_reduce.comp;
// SUM_DOTDEV makes batch norm backward's two sums (dy, and dy * (x - mean)) from one read of
// dy, into two strand buffers.
#include "hn_index.glsl"
layout(local_size_x = 64) in;
layout(rgba32f, binding = 0) readonly uniform imageBuffer x_t;
#define XV(i) imageLoad(x_t, int(i))
#if defined(DOTDEV) || defined(PRELU_GRAD) || defined(SUM_DOTDEV)
layout(rgba32f, binding = 1) readonly uniform imageBuffer dy_t;
#define DYV(i) imageLoad(dy_t, int(i))
#define NEXT_BINDING 2
#else
#define NEXT_BINDING 1
#endif
#if defined(SQDEV) || defined(DOTDEV) || defined(SUM_DOTDEV)
layout(std430, binding = NEXT_BINDING) readonly buffer M { float mean[]; };
layout(std430, binding = NEXT_BINDING + 1) writeonly buffer O { vec4 o[]; };
#define OUT_BINDING NEXT_BINDING + 1
#else
layout(std430, binding = NEXT_BINDING) writeonly buffer O { vec4 o[]; };
#define OUT_BINDING NEXT_BINDING
#endif
#ifdef SUM_DOTDEV
layout(std430, binding = OUT_BINDING + 1) writeonly buffer O2 { vec4 o_dy[]; };
#endif
// Offsets and inner in floats, as channel_reduce.comp (the host checks they are multiples of 4).
layout(push_constant) uniform Push { uint planes, plane0, channels, inner, x_off, dy_off, mean_off; } pc;
void main() {
  uint i = hn_global_index();
  uint g = i >> 6u, u = i & 63u;
  if (g >= pc.planes) return;
#if defined(SQDEV) || defined(DOTDEV) || defined(SUM_DOTDEV)
  float m = mean[pc.mean_off + (pc.plane0 + g) % pc.channels];
#endif
  vec4 s = vec4(0.0);
#ifdef SUM_DOTDEV
  vec4 sd = vec4(0.0);
#endif
  const uint n4 = pc.inner / 4u, base = g * n4;
  const uint xb = pc.x_off / 4u + base;
#if defined(DOTDEV) || defined(PRELU_GRAD) || defined(SUM_DOTDEV)
  const uint db = pc.dy_off / 4u + base;
#endif
  for (uint j = u; j < n4; j += 64u) {
    vec4 v = XV(xb + j);
#if defined(SQDEV)
    vec4 d = v - m;
    s += d * d;
#elif defined(DOTDEV)
    s += DYV(db + j) * (v - m);
#elif defined(SUM_DOTDEV)
    vec4 dv = DYV(db + j);
    sd += dv;
    s += dv * (v - m);
#elif defined(PRELU_GRAD)
    s += mix(v * DYV(db + j), vec4(0.0), greaterThan(v, vec4(0.0)));
#else
    s += v;
#endif
  }
  o[(pc.plane0 + g) * 64u + u] = s;
#ifdef SUM_DOTDEV
  o_dy[(pc.plane0 + g) * 64u + u] = sd;
#endif
}
