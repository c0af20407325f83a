#version 450
#extension GL_GOOGLE_include_directive : require
// reduce_splits.comp a vec4 a lane (count, off0 and off1 % 4 == 0: the host checks): the same
// sums in the same split order, so the same bits. llvmpipe turns every storage-buffer load of
// a lane into a scalar loop over the lanes (the scalar kernel was 9-12% of short grad-weight
// passes); imageLoad on a storage texel buffer is one inlined gather of whole vec4s.
#include "hn_index.glsl"
#include "conv_push.glsl"
layout(local_size_x = 64) in;
layout(rgba32f, binding = 0) readonly uniform imageBuffer part;  // splits slices of count floats
#ifdef ACCUMULATE
layout(std430, binding = 1) buffer Dst { vec4 dst[]; };
#else
layout(std430, binding = 1) writeonly buffer Dst { vec4 dst[]; };
#endif
void main() {
  const uint i = hn_global_index(), count4 = pc.count / 4u;
  if (i >= count4) return;
  vec4 acc = vec4(0.0);
  int at = int(pc.off0 / 4u + i);
  for (uint s = 0; s < pc.splits; ++s, at += int(count4)) acc += imageLoad(part, at);
#ifdef ACCUMULATE
  dst[pc.off1 / 4u + i] += acc;
#else
  dst[pc.off1 / 4u + i] = acc;
#endif
}
