#version 450
#extension GL_GOOGLE_include_directive : require
// Per-plane sums over a chunk of (n, c) planes of an [N, C, inner] tensor: workgroup g sums
// plane p = plane0 + g and writes out[p], which channel_combine then adds over n. One
// workgroup a plane keeps a GPU busy even with few channels. Lanes stride over positions in a fixed order, then a shared-memory tree, so
// results are deterministic (no float atomics). Variants pick the summand:
//   SUM x;  SQDEV (x - mean)^2;  DOTDEV dy * (x - mean);  PRELU_GRAD x <= 0 ? x * dy : 0.
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer X { float x[]; };
#if defined(DOTDEV) || defined(PRELU_GRAD)
layout(std430, binding = 1) readonly buffer DY { float dy[]; };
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
shared float part[256];
void main() {
  uint g = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;  // groups fold into y
  if (g >= pc.planes) return;  // uniform per workgroup, so no barrier is skipped by some lanes
  uint c = (pc.plane0 + g) % pc.channels;
  uint t = gl_LocalInvocationID.x;
#if defined(SQDEV) || defined(DOTDEV)
  float m = mean[pc.mean_off + c];
#endif
  float s = 0.0;
  uint base = g * pc.inner;
  for (uint j = t; j < pc.inner; j += 256u) {
    float v = x[pc.x_off + base + j];
#if defined(SQDEV)
    float d = v - m;
    s += d * d;
#elif defined(DOTDEV)
    s += dy[pc.dy_off + base + j] * (v - m);
#elif defined(PRELU_GRAD)
    s += v > 0.0 ? 0.0 : v * dy[pc.dy_off + base + j];
#else
    s += v;
#endif
  }
  part[t] = s;
  barrier();
  for (uint stride = 128u; stride > 0u; stride >>= 1) {
    if (t < stride) part[t] += part[t + stride];
    barrier();
  }
  if (t == 0u) o[pc.plane0 + g] = part[0];
}
