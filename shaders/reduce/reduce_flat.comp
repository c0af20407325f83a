#version 450
#extension GL_GOOGLE_include_directive : require
// One level of the deterministic sum tree: invocation i folds the FAN consecutive elements
// [i * FAN, (i + 1) * FAN) in order into dst[i]. The host repeats levels until one value is
// left; `square` is set on the first level, `scale` on the last. No shared memory or
// barriers: llvmpipe runs a workgroup's barriers as coroutine switches, which made the
// earlier 256-lane shared-memory tree run at a tenth of the copy bandwidth.
#include "hn_index.glsl"
#define FAN 16u
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Src { float src[]; };
layout(std430, binding = 1) writeonly buffer Dst { float dst[]; };
layout(push_constant) uniform Push { uint count; uint square; float scale; } pc;
void main() {
  uint i = hn_global_index();
  uint base = i * FAN;
  if (base >= pc.count) return;
  uint end = min(base + FAN, pc.count);
  float acc = 0.0;
  for (uint j = base; j < end; ++j) {
    float v = src[j];
    acc += pc.square != 0u ? v * v : v;
  }
  dst[i] = acc * pc.scale;
}
