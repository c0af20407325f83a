#version 450
#extension GL_GOOGLE_include_directive : require
// Partial sums over a chunk of (n, c) planes of an [N, C, inner] tensor: each plane is cut
// into `segments` interleaved strands (strand s holds positions s, s + segments, ...), and
// invocation (plane g, strand s) sums its strand in order into
// part[(plane0 + g) * segments + s]; channel_combine adds them over n and s in a fixed order,
// so results are deterministic without float atomics. No shared memory and no barriers:
// lavapipe runs a workgroup's barriers as coroutine switches, which made the earlier
// one-workgroup-a-plane tree the slowest kernel of a small network's step. Neighbouring
// strands read neighbouring floats, so a GPU's loads coalesce. Variants pick the summand:
//   SUM x;  SQDEV (x - mean)^2;  DOTDEV dy * (x - mean);  PRELU_GRAD x <= 0 ? x * dy : 0.
// With VEC4 a strand position is four floats (inner and offsets in vec4s), summed per
// component and folded (x + y) + (z + w) at the end.
#include "hn_index.glsl"
#include "hn_lanes.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer X { ELEM x[]; };
#if defined(DOTDEV) || defined(PRELU_GRAD)
layout(std430, binding = 1) readonly buffer DY { ELEM dy[]; };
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
layout(push_constant) uniform Push { uint planes, plane0, channels, inner, x_off, dy_off, mean_off, segments; } pc;
void main() {
  uint i = hn_global_index();
  if (i >= pc.planes * pc.segments) return;
  uint g = i / pc.segments, strand = i % pc.segments;
  uint c = (pc.plane0 + g) % pc.channels;
#if defined(SQDEV) || defined(DOTDEV)
  float m = mean[pc.mean_off + c];
#endif
  ELEM s = ELEM(0.0);
  uint base = g * pc.inner;
  for (uint j = strand; j < pc.inner; j += pc.segments) {
    ELEM v = x[pc.x_off + base + j];
#if defined(SQDEV)
    ELEM d = v - m;
    s += d * d;
#elif defined(DOTDEV)
    s += dy[pc.dy_off + base + j] * (v - m);
#elif defined(PRELU_GRAD)
    s += mix(v * dy[pc.dy_off + base + j], ELEM(0.0), POSITIVE(v));
#else
    s += v;
#endif
  }
#ifdef VEC4
  o[(pc.plane0 + g) * pc.segments + strand] = (s.x + s.y) + (s.z + s.w);
#else
  o[(pc.plane0 + g) * pc.segments + strand] = s;
#endif
}
