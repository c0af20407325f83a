#version 450
#extension GL_GOOGLE_include_directive : require
// First pass of the per-plane sums over a chunk of (n, c) planes of an [N, C, inner] tensor:
// invocation (plane g, strand t < 256) sums positions t, t + 256, ... in order into
// part[(plane0 + g) * 256 + t]; channel_tree folds each plane's 256 strands in a fixed tree
// and channel_combine adds the planes over n. No shared memory and no barriers: lavapipe runs
// a workgroup's barriers as coroutine switches, which made the earlier one-workgroup-a-plane
// version (the same sums in the same order, so the same bits) the slowest kernel of a small
// network's step. Variants pick the summand:
//   SUM x;  SQDEV (x - mean)^2;  DOTDEV dy * (x - mean);  PRELU_GRAD x <= 0 ? x * dy : 0.
#include "hn_index.glsl"
layout(local_size_x = 64) in;
// -DTEXEL: x and dy through r32f storage texel views (ops/texel_input.hpp: llvmpipe inlines
// imageLoad), the same values, so the same sums.
#ifdef TEXEL
layout(r32f, binding = 0) readonly uniform imageBuffer x_t;
#define XV(i) imageLoad(x_t, int(i)).x
#else
layout(std430, binding = 0) readonly buffer X { float x[]; };
#define XV(i) x[i]
#endif
#if defined(DOTDEV) || defined(PRELU_GRAD)
#ifdef TEXEL
layout(r32f, binding = 1) readonly uniform imageBuffer dy_t;
#define DYV(i) imageLoad(dy_t, int(i)).x
#else
layout(std430, binding = 1) readonly buffer DY { float dy[]; };
#define DYV(i) dy[i]
#endif
#define NEXT_BINDING 2
#else
#define NEXT_BINDING 1
#endif
#if defined(SQDEV) || defined(DOTDEV)
layout(std430, binding = NEXT_BINDING) readonly buffer M { float mean[]; };
layout(std430, binding = NEXT_BINDING + 1) writeonly buffer O { float o[]; };
#else
layout(std430, binding = NEXT_BINDING) writeonly buffer O { float o[]; };
#endif
layout(push_constant) uniform Push { uint planes, plane0, channels, inner, x_off, dy_off, mean_off; } pc;
void main() {
  uint i = hn_global_index();
  uint g = i >> 8u, t = i & 255u;
  if (g >= pc.planes) return;
  uint c = (pc.plane0 + g) % pc.channels;
#if defined(SQDEV) || defined(DOTDEV)
  float m = mean[pc.mean_off + c];
#endif
  float s = 0.0;
  uint base = g * pc.inner;
  for (uint j = t; j < pc.inner; j += 256u) {
    float v = XV(pc.x_off + base + j);
#if defined(SQDEV)
    float d = v - m;
    s += d * d;
#elif defined(DOTDEV)
    s += DYV(pc.dy_off + base + j) * (v - m);
#elif defined(PRELU_GRAD)
    s += v > 0.0 ? 0.0 : v * DYV(pc.dy_off + base + j);
#else
    s += v;
#endif
  }
  o[(pc.plane0 + g) * 256u + t] = s;
}
