#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// The rows of x extended by their border for filter_x_quads.comp with many taps: padded vec4 j of
// a row is the row's vec4 j - A as the border folds it (the border blocks' own fetch), so every
// block of the filter runs the interior kernel. The row's own vec4s are copied by -DPLAIN, the
// rest folded (two loads and selects a vec4, several times a copy's cost per vec4, but only 2A
// vec4s a row). Why: the border kernel's fold in every tap step
// made its eighth of a 51-tap pass's outputs cost as much as the other seven eighths (perf), while
// this copy costs one more read and write of the image.
// 8 consecutive padded vec4s by 8 rows: the folded part is only 2A vec4s a row, and llvmpipe
// runs a workgroup's 8-lane vectors whether or not their lanes return early (64 lanes along one
// row left 50 of 64 idle there).
layout(local_size_x = 8, local_size_y = 8) in;
#ifdef TEXEL
layout(rgba32f, binding = 0) readonly uniform imageBuffer srct;
#define LD(i) imageLoad(srct, int(i))
#else
layout(std430, binding = 0) readonly buffer Src { vec4 src[]; };
#define LD(i) src[i]
#endif
layout(std430, binding = 1) writeonly buffer Dst { vec4 dst[]; };
// rows of W4 vec4s in, of P4 out; A: the padded vec4s left of the row; lanes x < n: padded
// vec4s j = j0 + x, then j1 + x - (j1 - j0)... as two ranges: [j0, j0 + n0) and [j1, j1 + n - n0).
layout(push_constant) uniform Push { uint W4; uint rows; int A; uint P4; uint border; uint j0; uint n0; uint j1; uint n; } pc;
#ifdef PLAIN
// -DPLAIN: the row's own vec4s (A <= j < A + W4), a plain copy.
vec4 fetch(uint base, int qv) { return LD(base + uint(qv)); }
#else
#include "x_fold_fetch.glsl"
#endif

void main() {
  const uint x = gl_GlobalInvocationID.x, r = gl_GlobalInvocationID.y;
  if (x >= pc.n || r >= pc.rows) return;
  const uint j = x < pc.n0 ? pc.j0 + x : pc.j1 + (x - pc.n0);
  dst[r * pc.P4 + j] = fetch(r * pc.W4, int(j) - pc.A);
}
