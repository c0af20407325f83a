#version 450
#extension GL_GOOGLE_include_directive : require
// grad-bias: db[k] = sum over n, p, q of dy. Workgroup (k, z) sums positions
// [z*split_rows, (z+1)*split_rows) of the flattened (n, p*Q+q) range; each lane a fixed
// strided subset, then a fixed-shape tree in shared memory, into partial slice z (added up
// by reduce_splits.comp): the same bits every run, and no lane loops past llvmpipe's limit.
#include "conv_push.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer DY { float dy[]; };
layout(std430, binding = 1) writeonly buffer DB { float db[]; };
shared float part[64];
void main() {
  uint k = gl_WorkGroupID.x, z = gl_WorkGroupID.z, lane = gl_LocalInvocationID.x, pq = pc.P * pc.Q;
  uint end = min((z + 1u) * pc.split_rows, pc.N * pq);
  float acc = 0.0;
  for (uint i = z * pc.split_rows + lane; i < end; i += 64u) acc += dy[pc.off0 + ((i / pq) * pc.K + k) * pq + i % pq];
  part[lane] = acc;
  barrier();
  for (uint width = 32u; width > 0u; width >>= 1) {
    if (lane < width) part[lane] += part[lane + width];
    barrier();
  }
  if (lane == 0u) db[pc.off1 + z * pc.K + k] = part[0];
}
