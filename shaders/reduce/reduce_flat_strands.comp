#version 450
#extension GL_GOOGLE_include_directive : require
// One level of the deterministic sum tree, first pass: the level folds each run of 2048
// consecutive elements (a group) into one value; strand l (< 256) of group g sums elements
// g * 2048 + k * 256 + l for k = 0..7 in order into part[g * 256 + l], and reduce_flat_tree
// folds each group's 256 strands pairwise. These are the sums and the order of the earlier
// one-workgroup-a-group kernel (256 lanes, then a shared-memory tree), so its bits, without
// its barriers (llvmpipe runs them as coroutine switches). An invocation makes four
// neighbouring strands from one vec4 load a step (llvmpipe pays about the same for a vec4
// load as for a scalar one). With -DTAIL it makes the strands of the one partial group
// (g = count / 2048) from scalars up to `count`, into part bound at that group; a separate
// variant, since llvmpipe ran the tail's masked loads in every lane of the bulk kernel.
#include "hn_index.glsl"
layout(local_size_x = 64) in;
#ifdef TAIL
layout(std430, binding = 0) readonly buffer Src { float src[]; };
#else
layout(std430, binding = 0) readonly buffer Src4 { vec4 src4[]; };
#endif
layout(std430, binding = 1) writeonly buffer Part { vec4 part[]; };
layout(push_constant) uniform Push { uint count; uint square; float scale; } pc;

#ifdef TAIL
// Element j's summand, or +0.0 past the end (the old kernel skipped those; adding +0.0 to a
// sum that starts at +0.0 leaves its bits).
float term(uint j) {
  if (j >= pc.count) return 0.0;
  float v = src[j];
  return pc.square != 0u ? v * v : v;
}
#endif

void main() {
  uint i = hn_global_index();
  vec4 acc = vec4(0.0);
#ifdef TAIL
  if (i >= 64u) return;
  uint base = pc.count / 2048u * 2048u + 4u * i;
  for (uint k = 0u; k < 8u; ++k) {  // components by name: a dynamic index puts acc in memory
    uint j = base + k * 256u;
    acc.x += term(j);
    acc.y += term(j + 1u);
    acc.z += term(j + 2u);
    acc.w += term(j + 3u);
  }
#else
  uint g = i >> 6u, lane = i & 63u;
  if (g >= pc.count / 2048u) return;
  for (uint k = 0u; k < 8u; ++k) {
    vec4 v = src4[g * 512u + k * 64u + lane];
    acc += pc.square != 0u ? v * v : v;
  }
#endif
  part[i] = acc;
}
