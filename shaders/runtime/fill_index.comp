#version 450
#extension GL_GOOGLE_include_directive : require
// dst[i] = i * STRIDE + OFFSET with the workgroup size and both terms from specialization
// constants: the spec-constant path of Kernel. (Spec-constant workgroup sizes are slow on
// lavapipe, so hot kernels fix local_size in the source or through variant defines.)
#include "hn_index.glsl"
layout(local_size_x_id = 0) in;
layout(constant_id = 1) const uint STRIDE = 1;
layout(constant_id = 2) const int OFFSET = 0;
layout(std430, binding = 0) writeonly buffer Dst { int dst[]; };
layout(push_constant) uniform Push { uint count; } pc;
void main() {
  uint i = hn_global_index();
  if (i < pc.count) dst[i] = int(i * STRIDE) + OFFSET;
}
