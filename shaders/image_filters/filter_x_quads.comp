#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// 1-D correlation along x for widths that are multiples of 4: a lane makes WT consecutive
// output vec4s of one row. llvmpipe pays about as much for a per-lane vec4 load as for a
// scalar one, so the taps go four at a time (kq: the taps
// shifted right by 4 A - r and zero-padded to S vec4s) over a sliding window of WT + 1 input
// vec4s: WT + S loads for 4 WT outputs instead of 4 WT (2 r + 1). Each output adds its taps
// in increasing order from 0, as filter1d.comp (a padded zero tap adds +0, which changes no
// sum). Without -DBORDER the lane's window must lie inside the row (the host dispatches the
// border blocks separately with -DBORDER), so the interior runs no border code (border code
// in every lane made the whole pass 2-4x slower).
#ifdef BORDER
layout(local_size_x = 1, local_size_y = 64) in;  // a vector: 8 rows of one border block
#else
layout(local_size_x = 8, local_size_y = 8) in;  // a vector: 8 consecutive blocks of one row
#endif
#ifdef TEXEL
// -DTEXEL: the input through a storage texel buffer (rgba32f): llvmpipe inlines imageLoad,
// while a per-lane storage-buffer load is a scalar load a lane.
layout(rgba32f, binding = 0) readonly uniform imageBuffer srct;
#define LD(i) imageLoad(srct, int(i))
#else
layout(std430, binding = 0) readonly buffer Src { vec4 src[]; };
#define LD(i) src[i]
#endif
#ifdef UBO_TAPS
// -DUBO_TAPS=n: the tap quads from a uniform buffer of n (the host pads them): gallivm reads a
// storage buffer lane by lane with a bounds check even at a uniform index, a uniform buffer at a
// uniform index with one load (the padded 51-tap pass, session 14: 9.5 -> 8.8 ms).
layout(std140, binding = 1) uniform Taps { vec4 kq[UBO_TAPS]; };
#else
layout(std430, binding = 1) readonly buffer Taps { vec4 kq[]; };
#endif
layout(std430, binding = 2) writeonly buffer Dst { vec4 dst[]; };
// Blocks b0 + x < b1 of WT vec4s; rows: planes x H flattened; A: vec4s left of a block its taps
// reach; in_W4: the input's row length in vec4s (W4, or pad_x_quads.comp's padded rows, with A 0).
layout(push_constant) uniform Push { uint W4; uint rows; int A; int S; uint border; uint b0; uint b1; uint in_W4; } pc;

#ifdef BORDER
#include "x_fold_fetch.glsl"
#else
vec4 fetch(uint base, int qv) { return LD(base + uint(qv)); }
#endif

void main() {
  const uint b = pc.b0 + gl_GlobalInvocationID.x, r = gl_GlobalInvocationID.y;
  if (b >= pc.b1 || r >= pc.rows) return;
  const uint base = r * pc.in_W4, out_base = r * pc.W4;
  const int q0 = int(b) * WT, qa = q0 - pc.A;
  vec4 win[WT + 1], h[WT];
  [[unroll]] for (int w = 0; w < WT; ++w) {
    win[w] = fetch(base, qa + w);
    h[w] = vec4(0.0);
  }
  for (int s = 0; s < pc.S; ++s) {  // window: vec4s qa + s .. qa + s + WT
    win[WT] = fetch(base, qa + s + WT);
    const vec4 k = kq[s];
    [[unroll]] for (int w = 0; w < WT; ++w)
      [[unroll]] for (int c = 0; c < 4; ++c)
        [[unroll]] for (int d = 0; d < 4; ++d) h[w][c] += k[d] * (c + d < 4 ? win[w][c + d] : win[w + 1][c + d - 4]);
    [[unroll]] for (int w = 0; w < WT; ++w) win[w] = win[w + 1];
  }
  [[unroll]] for (int w = 0; w < WT; ++w)
    if (q0 + w < int(pc.W4)) dst[out_base + uint(q0 + w)] = h[w];
}
