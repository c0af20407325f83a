#version 450
#extension GL_GOOGLE_include_directive : require
// grad-bias: db[k] = sum over n, p, q of dy. One workgroup per channel; each lane sums a
// fixed strided subset, then a fixed-shape tree in shared memory: the same bits every run.
// has_bias != 0 adds onto db (a later batch chunk of a tensor too large for one binding).
#include "conv_push.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer DY { float dy[]; };
layout(std430, binding = 1) buffer DB { float db[]; };
shared float part[64];
void main() {
  uint k = gl_WorkGroupID.x, lane = gl_LocalInvocationID.x, pq = pc.P * pc.Q;
  float acc = 0.0;
  for (uint n = 0; n < pc.N; ++n) {
    uint base = pc.off0 + (n * pc.K + k) * pq;
    for (uint j = lane; j < pq; j += 64u) acc += dy[base + j];
  }
  part[lane] = acc;
  barrier();
  for (uint width = 32u; width > 0u; width >>= 1) {
    if (lane < width) part[lane] += part[lane + width];
    barrier();
  }
  if (lane == 0u) db[pc.off1 + k] = (pc.has_bias != 0u ? db[pc.off1 + k] : 0.0) + part[0];
}
