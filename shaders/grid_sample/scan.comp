#version 450
#extension GL_GOOGLE_include_directive : require
// Exclusive prefix sum of uint counts (exact: integers) in three passes over blocks of 256:
// -DSUMS per-block totals (and the longest count), -DTOP one invocation scans the totals, -DAPPLY writes each
// element's offset (and the grand total at offset[T]).
#include "hn_index.glsl"
#define BLOCK 256u
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Count { uint cnt[]; };
layout(std430, binding = 1) buffer Blocks { uint block_sum[]; };
#ifdef APPLY
layout(std430, binding = 2) writeonly buffer Offset { uint offset[]; };
#endif
#ifdef SUMS
// The longest count, and the pixels whose count exceeds `trips` (zeroed first).
layout(std430, binding = 2) buffer Longest { uint longest; uint nlong; uint long_list[]; };
#endif
layout(push_constant) uniform Push { uint T; uint blocks; uint trips; } pc;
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
  uint s = 0u, m = 0u;
  for (uint j = begin; j < end; ++j) {
    uint c = cnt[j];
    s += c;
    m = max(m, c);
    if (c > pc.trips) long_list[atomicAdd(nlong, 1u)] = j;  // any order: each is summed alone
  }
  block_sum[b] = s;
  atomicMax(longest, m);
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
