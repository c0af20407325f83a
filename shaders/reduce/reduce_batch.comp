#version 450
#extension GL_GOOGLE_include_directive : require
// dst[j] = scale * sum_n f(src[n * inner + j]) in order n = 0..batch-1 (deterministic); with
// `accumulate` the sum continues from dst[j] (a later batch piece of a tensor split to fit).
#include "hn_index.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Src { float src[]; };
layout(std430, binding = 1) buffer Dst { float dst[]; };
layout(push_constant) uniform Push { uint inner; uint batch; uint accumulate; uint square; float scale; } pc;
void main() {
  uint j = hn_global_index();
  if (j >= pc.inner) return;
  float acc = pc.accumulate != 0 ? dst[j] : 0.0;
  for (uint n = 0; n < pc.batch; ++n) {
    float v = src[n * pc.inner + j];
    acc += pc.square != 0 ? v * v : v;
  }
  dst[j] = acc * pc.scale;
}
