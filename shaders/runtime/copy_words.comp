#version 450
#extension GL_GOOGLE_include_directive : require
// dst[i] = src[i] over `count` elements of 4 words (or 1 with -DSCALAR); the runtime bench
// and large-tensor tests use it. The workgroup size is fixed in the source: on lavapipe a
// specialization-constant size (local_size_x_id) made this copy 20x slower.
#include "hn_index.glsl"
layout(local_size_x = 256) in;
#ifdef SCALAR
#define ELEM uint
#else
#define ELEM uvec4
#endif
#ifdef TEXEL
// -DTEXEL: the source through an rgba32ui storage texel buffer, as the texel-input kernels read
// theirs (llvmpipe inlines imageLoad; it loads a per-lane storage-buffer value lane by lane).
layout(rgba32ui, binding = 0) readonly uniform uimageBuffer srct;
#define SRC(i) imageLoad(srct, int(i))
#else
layout(std430, binding = 0) readonly buffer Src { ELEM src[]; };
#define SRC(i) src[i]
#endif
layout(std430, binding = 1) writeonly buffer Dst { ELEM dst[]; };
layout(push_constant) uniform Push { uint count; } pc;
void main() {
  uint i = hn_global_index();
  if (i < pc.count) dst[i] = SRC(i);
}
