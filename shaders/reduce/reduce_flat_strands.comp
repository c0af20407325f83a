#version 450
#extension GL_GOOGLE_include_directive : require
// One level of the deterministic sum tree, first pass: the level folds each run of 2048
// consecutive elements (a group) into one value; strand l (< 256) of group g sums elements
// g * 2048 + k * 256 + l for k = 0..7 in order into part[g * 256 + l], and reduce_flat_tree
// folds each group's 256 strands pairwise. These are the sums and the order of the earlier
// one-workgroup-a-group kernel (256 lanes, then a shared-memory tree), so its bits, without
// its barriers (llvmpipe runs them as coroutine switches). One strand a lane: neighbouring
// lanes read neighbouring floats, which llvmpipe's code turns into vector loads (measured
// faster than four strands a lane from vec4 loads, which stay per-lane gathers). With -DTAIL
// it makes the strands of the one partial group (g = count / 2048) up to `count`, into part
// bound at that group: a separate variant, since llvmpipe ran the tail's masked loads in
// every lane when the bulk kernel held them too.
#include "hn_index.glsl"
layout(local_size_x = 256) in;
#ifdef QUAD
// -DQUAD: four strands a lane (4u .. 4u + 3 of a group) from one rgba32f texel a step: component
// e sums elements g * 2048 + k * 256 + 4u + e for k = 0..7 in order, strand 4u + e's sum, so
// the same bits (with texel views four floats cost about one; the storage-buffer vec4 loads
// this comment's first paragraph measured stay per-lane gathers).
layout(rgba32f, binding = 0) readonly uniform imageBuffer src4_t;
layout(std430, binding = 1) writeonly buffer Part { vec4 part4[]; };
#elif defined(TEXEL)
// -DTEXEL: the source through an r32f storage texel view (ops/texel_input.hpp: llvmpipe
// inlines imageLoad), the same values in the same sums, so the same bits.
layout(r32f, binding = 0) readonly uniform imageBuffer src_t;
#define SRC(i) imageLoad(src_t, int(i)).x
#else
layout(std430, binding = 0) readonly buffer Src { float src[]; };
#define SRC(i) src[i]
#endif
#ifndef QUAD
layout(std430, binding = 1) writeonly buffer Part { float part[]; };
#endif
layout(push_constant) uniform Push { uint count; uint square; float scale; } pc;
void main() {
  uint i = hn_global_index();
#ifdef QUAD
  const uint g = i >> 6u, u = i & 63u;
  if (g >= pc.count / 2048u) return;
  vec4 acc = vec4(0.0);
  for (uint k = 0u; k < 8u; ++k) {
    vec4 v = imageLoad(src4_t, int(g * 512u + k * 64u + u));
    acc += pc.square != 0u ? v * v : v;
  }
  part4[g * 64u + u] = acc;
#else
  uint g = i >> 8u, lane = i & 255u;
#endif
#if defined(QUAD)
#elif defined(TAIL)
  if (g > 0u) return;
  uint base = pc.count / 2048u * 2048u + lane;
  float acc = 0.0;
  for (uint k = 0u; k < 8u; ++k) {
    uint j = base + k * 256u;
    if (j < pc.count) {
      float v = SRC(j);
      acc += pc.square != 0u ? v * v : v;
    }
  }
  part[i] = acc;
#elif defined(GROUPS)
  // -DGROUPS: a lane makes strand `lane` of GROUPS consecutive groups (fewer invocations for
  // the same loads; each strand's sum and order unchanged).
  for (uint j = 0u; j < GROUPS; ++j) {
    const uint gj = g * GROUPS + j;
    if (gj < pc.count / 2048u) {
      float acc = 0.0;
      for (uint k = 0u; k < 8u; ++k) {
        float v = SRC(gj * 2048u + k * 256u + lane);
        acc += pc.square != 0u ? v * v : v;
      }
      part[gj * 256u + lane] = acc;
    }
  }
#else
  if (g >= pc.count / 2048u) return;
  float acc = 0.0;
  for (uint k = 0u; k < 8u; ++k) {
    float v = SRC(g * 2048u + k * 256u + lane);
    acc += pc.square != 0u ? v * v : v;
  }
  part[i] = acc;
#endif
}
