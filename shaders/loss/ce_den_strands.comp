#version 450
#extension GL_GOOGLE_include_directive : require
// The first level of sum(ce_den) made from the labels (and weights) directly: the -DQUAD strands
// of reduce_flat_strands.comp (component e of lane u of group g sums the shares of pixels
// g * 2048 + k * 256 + 4u + e, k = 0..7 in order) of ce_den.comp's per-pixel shares, which are
// then never written and read back. The same values in the same sums, so the same bits;
// reduce_flat_tree.comp folds the strands as it does for sum().
#include "hn_index.glsl"
layout(local_size_x = 256) in;
layout(rgba32i, binding = 0) readonly uniform iimageBuffer labels_t;
layout(std430, binding = 1) writeonly buffer Part { vec4 part4[]; };
#ifdef WEIGHTED
layout(rgba32f, binding = 2) readonly uniform imageBuffer w_t;
#endif
layout(push_constant) uniform Push { uint C; uint inner; uint pixels; int ignore_index; uint mode; } pc;
void main() {
  const uint i = hn_global_index(), g = i >> 6u, u = i & 63u;
  if (g >= pc.pixels / 2048u) return;
  vec4 acc = vec4(0.0);
  for (uint k = 0u; k < 8u; ++k) {
    const int t = int(g * 512u + k * 64u + u);
    const ivec4 label = imageLoad(labels_t, t);
    const bvec4 counted = bvec4(uvec4(notEqual(label, ivec4(pc.ignore_index))) & uvec4(greaterThanEqual(label, ivec4(0))) &
                                uvec4(lessThan(label, ivec4(pc.C))));
    vec4 weight = vec4(1.0);
#ifdef WEIGHTED
    weight = imageLoad(w_t, t);
#endif
    acc += pc.mode == 2u ? vec4(1.0) : mix(vec4(0.0), pc.mode == 0u ? weight : vec4(1.0), counted);
  }
  part4[g * 64u + u] = acc;
}
