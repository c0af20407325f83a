#version 450
#extension GL_GOOGLE_include_directive : require
// dst[i] = src[i] * scale with the source read through a uniform texel buffer: exercises
// texel bindings, which the lavapipe GEMM kernels rely on.
#include "hn_index.glsl"
layout(local_size_x = 64) in;
layout(binding = 0) uniform samplerBuffer src;
layout(std430, binding = 1) writeonly buffer Dst { vec4 dst[]; };
layout(push_constant) uniform Push { uint count; float scale; } pc;
void main() {
  uint i = hn_global_index();
  if (i < pc.count) dst[i] = texelFetch(src, int(i)) * pc.scale;
}
