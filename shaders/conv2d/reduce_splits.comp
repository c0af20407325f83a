#version 450
#extension GL_GOOGLE_include_directive : require
// dst[i] = sum over s of part[s * count + i], in split order: the deterministic second half
// of the split-K grad-weight (no float atomics, identical bits run to run). ACCUMULATE adds
// the sum to dst (the partials of a later group of batch chunks).
#include "hn_index.glsl"
#include "conv_push.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Part { float part[]; };
#ifdef ACCUMULATE
layout(std430, binding = 1) buffer Dst { float dst[]; };
#else
layout(std430, binding = 1) writeonly buffer Dst { float dst[]; };
#endif
void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  float acc = 0.0;
  for (uint s = 0; s < pc.splits; ++s) acc += part[pc.off0 + s * pc.count + i];
#ifdef ACCUMULATE
  dst[pc.off1 + i] += acc;
#else
  dst[pc.off1 + i] = acc;
#endif
}
