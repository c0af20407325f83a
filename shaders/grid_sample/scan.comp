#version 450
#extension GL_GOOGLE_include_directive : require
// Exclusive prefix sum of uint counts (exact: integers) in three passes over blocks of 256:
// -DSUMS per-block totals, -DTOP one invocation scans the totals, -DAPPLY writes each
// element's offset (and the grand total at offset[T]).
#include "hn_index.glsl"
#define BLOCK 256u
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Count { uint cnt[]; };
layout(std430, binding = 1) buffer Blocks { uint block_sum[]; };
#ifdef APPLY
layout(std430, binding = 2) writeonly buffer Offset { uint offset[]; };
#endif
layout(push_constant) uniform Push { uint T; uint blocks; } pc;
void main() {
  uint b = hn_global_index();
#ifdef TOP
  if (b != 0u) return;
  uint run = 0u;
  for (uint j = 0u; j < pc.blocks; ++j) {
    uint s = block_sum[j];
    block_sum[j] = run;
    run += s;
  }
#else
  if (b >= pc.blocks) return;
  uint begin = b * BLOCK, end = min(begin + BLOCK, pc.T);
#ifdef SUMS
  uint s = 0u;
  for (uint j = begin; j < end; ++j) s += cnt[j];
  block_sum[b] = s;
#else
  uint run = block_sum[b];
  for (uint j = begin; j < end; ++j) {
    offset[j] = run;
    run += cnt[j];
  }
  if (end == pc.T) offset[pc.T] = run;
#endif
#endif
}
