#version 450
#extension GL_GOOGLE_include_directive : require
// Input-gradient lists, step 1 (count) or with -DPLACE step 3: for each (n, p) and in-bounds
// corner k, count one entry for input pixel t, or place key p * 4 + k into t's list (the slot
// comes from an atomic countdown, so the order is fixed later by bucket_sort).
#include "hn_index.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Grid { vec2 grid[]; };
layout(std430, binding = 1) buffer Count { uint cnt[]; };
#ifdef PLACE
layout(std430, binding = 2) readonly buffer Offset { uint offset[]; };
layout(std430, binding = 3) writeonly buffer Keys { uint keys[]; };
layout(std430, binding = 4) writeonly buffer Owner { uint owner[]; };  // the list of each slot
#endif
#include "bilinear.glsl"
void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  uint hw = pc.Hout * pc.Wout, n = i / hw, p = i % hw;
  vec2 g = grid[i];
  Bilinear b = bilinear(g.x, g.y);
  for (uint k = 0; k < 4u; ++k) {
    uint off;
    if (!corner_inside(b, k, off)) continue;
    uint t = n * pc.Hin * pc.Win + off;
#ifdef PLACE
    uint left = atomicAdd(cnt[t], 0xffffffffu);  // countdown: slots left - 1 .. 0
    keys[offset[t] + left - 1u] = p * 4u + k;
    owner[offset[t] + left - 1u] = t;
#else
    atomicAdd(cnt[t], 1u);
#endif
  }
}
