#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#ifdef STORE64W
#extension GL_ARB_gpu_shader_int64 : require
#endif
// A separable KX x KY correlation in one pass (widths a multiple of 4, KX in 3..9, KY odd):
// x along rows first, then y, as two filter1d passes would, without the intermediate image
// (two passes move twice the bytes). A lane owns a block of WT output vec4s and M rows: for
// each input row it loads the block and one vec4 on each side, makes the row's x result in
// registers, and keeps the last KY of them as the window of the y taps, so every input vec4
// is read by about (WT + 2) / WT lanes and every output written once. Neighbouring lanes own
// neighbouring blocks, so a vector's loads are one contiguous span (as in the copy kernel).
// Each sum adds its taps in increasing order from 0, as filter1d.comp. Without -DBORDER the
// lane's rows and columns must lie inside the plane; the host dispatches the border row tiles
// (-DBORDER, y folded) and the first and last block (-DBORDER with xb: x folded) apart, so the
// interior runs no border code.
layout(local_size_x = 64) in;  // a vector: 8 neighbouring blocks of a row tile (or of two)
#ifdef TEXEL
// -DTEXEL: the input through a storage texel buffer (rgba32f): llvmpipe inlines imageLoad,
// while a per-lane storage-buffer load is a scalar load a lane.
layout(rgba32f, binding = 0) readonly uniform imageBuffer srct;
#define LD(i) imageLoad(srct, int(i))
#else
layout(std430, binding = 0) readonly buffer Src { vec4 src[]; };
#define LD(i) src[i]
#endif
#ifdef STORE64W
// -DSTORE64W (WT even, W4 even; the interior and -DROWS): two output vec4s as one u64vec4,
// since llvmpipe stores a storage buffer one component at a time in a per-lane loop: half the
// stores' lane loops (4 components instead of 8; the same bits).
layout(std430, binding = 1) writeonly buffer Dst { u64vec4 dst8[]; };
#define PACK2(v) packUint2x32(floatBitsToUint(v))
#else
layout(std430, binding = 1) writeonly buffer Dst { vec4 dst[]; };
#endif
// Normal: blocks b0 .. b1 - 1 of row tiles t0 .. t1 - 1. edge != 0: (tile t0 + x / 2, block 0
// or eb1), tiles below t1. M is a multiple of KY. xb: fold x (the first and last block, or narrow images).
layout(push_constant) uniform Push {
  uint W4; uint H; uint border; uint xb; uint edge; uint b0; uint b1; uint eb1; uint t0; uint t1;
  float kx[9]; float ky[9];
  uint planes;  // -DEDGE_PLANES with edge != 0: the planes the lanes cover
} pc;

#define RX (KX / 2)
#define RY (KY / 2)
// XT, YT: the taps of the axis, 0 from the push constants, else fixed (three taps): 1 {-1, 0, 1},
// 2 {1, 2, 1}, 3 {-0.5, 0, 0.5}. The fixed forms skip the zero and unit products and give the
// bits of filter1d.comp's sum for finite inputs (its adds of -a, +-0 and c, exact scalings by 2
// and 0.5).
#ifndef XT
#define XT 0
#endif
#ifndef YT
#define YT 0
#endif
#define TAPS3(T, a, b, c) (T == 1 ? (c) - (a) : (T == 2 ? ((a) + 2.0 * (b)) + (c) : 0.5 * ((c) - (a))))

#ifdef BORDER
#include "border_map.glsl"
// border_map kept in the line (-1: a zero border): indices past one fold only occur for
// outputs the lane does not store, and must not read outside the binding.
int inside(int j, int L) { return clamp(border_map(j, L), -1, L - 1); }
#ifdef ROWS
// -DROWS (with -DBORDER): the border row tiles of the interior blocks (xb = 0) without the x
// fold, which llvmpipe ran under a mask in every lane even where xb was 0 (a branch is masks).
vec4 fetch(uint row, int qv) { return LD(row + uint(qv)); }
#elif defined(XFOLD)
// -DXFOLD (with -DBORDER): the dispatches that fold x (xb = 1: the first and last block of
// every tile, narrow images) once -DROWS takes the row tiles: no plain load beside the fold,
// and the fold from two vec4 loads and selects (filter_x_quads.comp's border fetch) instead of
// four. The four columns of a vec4 that a stored output reads fold to consecutive ones (or one,
// or none) within two neighbouring vec4s, so those get the same elements; columns past one
// fold get in-binding values that only outputs the lane does not store read.
float pick(vec4 a, vec4 b, int j) {  // element j (0..7) of the pair a, b
  const vec4 v = j < 4 ? a : b;
  const int e = j & 3;
  return e == 0 ? v.x : (e == 1 ? v.y : (e == 2 ? v.z : v.w));
}
vec4 fetch(uint row, int qv) {
  const int W = 4 * int(pc.W4);
  ivec4 m;
  [[unroll]] for (int e = 0; e < 4; ++e) m[e] = inside(4 * qv + e, W);
  const int a = max(min(m.x, m.w), 0) / 4, b = min(a + 1, int(pc.W4) - 1);
  const vec4 va = LD(row + uint(a)), vb = LD(row + uint(b));
  vec4 v;
  [[unroll]] for (int e = 0; e < 4; ++e) v[e] = m[e] < 0 ? 0.0 : pick(va, vb, m[e] - 4 * a);
  return v;
}
#else
vec4 fetch(uint row, int qv) {
  if (pc.xb == 0u) return LD(row + uint(qv));
  const int W = 4 * int(pc.W4);
  vec4 v;
  [[unroll]] for (int e = 0; e < 4; ++e) {
    const int m = inside(4 * qv + e, W);
    v[e] = m < 0 ? 0.0 : LD(row + uint(m >> 2))[m & 3];
  }
  return v;
}
#endif
#else
vec4 fetch(uint row, int qv) { return LD(row + uint(qv)); }
#endif

// The x pass of row y for the lane's WT vec4s from vec4 c0 on.
void xrow(uint plane, int y, int c0, const float kx[KX], out vec4 h[WT]) {
#ifdef BORDER
  const int yr = inside(y, int(pc.H));
  const uint row = plane + uint(max(yr, 0)) * pc.W4;
#else
  const uint row = plane + uint(y) * pc.W4;
#endif
  vec4 v[WT + 2];
  [[unroll]] for (int j = 0; j < WT + 2; ++j) v[j] = fetch(row, c0 - 1 + j);
  [[unroll]] for (int w = 0; w < WT; ++w)
    [[unroll]] for (int c = 0; c < 4; ++c) {
      const int e0 = 4 + 4 * w + c - RX;
#if XT == 0
      float a = 0.0;
      [[unroll]] for (int t = 0; t < KX; ++t) a += kx[t] * v[(e0 + t) >> 2][(e0 + t) & 3];
      h[w][c] = a;
#else
      h[w][c] = TAPS3(XT, v[e0 >> 2][e0 & 3], v[(e0 + 1) >> 2][(e0 + 1) & 3], v[(e0 + 2) >> 2][(e0 + 2) & 3]);
#endif
    }
#ifdef BORDER
  [[unroll]] for (int w = 0; w < WT; ++w) h[w] = yr < 0 ? vec4(0.0) : h[w];
#endif
}

void main() {
  const uint i = gl_GlobalInvocationID.x;
  const bool edge = pc.edge != 0u;
  // Normal: (block, tile) flattened, blocks fastest (one division a lane, for 4 WT M outputs).
  const uint nb = pc.b1 - pc.b0;
#ifdef EDGE_PLANES
  // -DEDGE_PLANES: the edge lanes (2 a tile) run over (side, tile, plane) flattened, so a group
  // is busy across planes instead of 2 (t1 - t0) lanes of 64 a plane (llvmpipe runs idle SIMD
  // rows masked, at full cost); the same lanes' work, so the same bits.
  const uint per = 2u * (pc.t1 - pc.t0), pl = edge ? i / per : gl_GlobalInvocationID.z, e = edge ? i - pl * per : i;
  if (edge && pl >= pc.planes) return;
#else
  const uint pl = gl_GlobalInvocationID.z, e = i;
#endif
  const uint b = edge ? ((e & 1u) != 0u ? pc.eb1 : 0u) : pc.b0 + e % nb;
  const uint tile = pc.t0 + (edge ? e >> 1 : e / nb);
  if (tile >= pc.t1) return;
  const uint plane = pl * pc.H * pc.W4;
  const int y0 = int(tile) * M, c0 = int(b) * WT;
  // The taps in registers: loads from the push constants would be repeated after every store,
  // which may alias them as far as the compiler knows.
  float kx[KX], ky[KY];
  [[unroll]] for (int t = 0; t < KX; ++t) kx[t] = pc.kx[t];
  [[unroll]] for (int t = 0; t < KY; ++t) ky[t] = pc.ky[t];
  // The last KY x rows in a ring whose slots are renamed at compile time: KY rows a trip.
  vec4 win[KY][WT];
  [[unroll]] for (int j = 0; j < KY - 1; ++j) xrow(plane, y0 - RY + j, c0, kx, win[j]);
#ifdef BORDER
  const int trips = (min(M, int(pc.H) - y0) + KY - 1) / KY;  // the last tile stops at the plane's end
#else
  const int trips = M / KY;
#endif
  for (int g = 0; g < trips; ++g) {
    [[unroll]] for (int j = 0; j < KY; ++j) {
      const int y = y0 + g * KY + j;
      xrow(plane, y + RY, c0, kx, win[(KY - 1 + j) % KY]);
      const uint row = plane + uint(y) * pc.W4 + uint(c0);
      vec4 acc[WT];
      [[unroll]] for (int w = 0; w < WT; ++w) {
#if YT == 0
        acc[w] = vec4(0.0);
        [[unroll]] for (int t = 0; t < KY; ++t) acc[w] += ky[t] * win[(j + t) % KY][w];
#else
        acc[w] = TAPS3(YT, win[j % KY][w], win[(j + 1) % KY][w], win[(j + 2) % KY][w]);
#endif
      }
#ifdef STORE64W
#ifdef BORDER
      if (y < int(pc.H))  // -DROWS: interior blocks, every column inside
#endif
        [[unroll]] for (int w = 0; w < WT; w += 2)
          dst8[(row + uint(w)) / 2u] = u64vec4(PACK2(acc[w].xy), PACK2(acc[w].zw), PACK2(acc[w + 1].xy), PACK2(acc[w + 1].zw));
#else
      [[unroll]] for (int w = 0; w < WT; ++w) {
#ifdef BORDER
        if (y < int(pc.H) && c0 + w < int(pc.W4)) dst[row + uint(w)] = acc[w];
#else
        dst[row + uint(w)] = acc[w];
#endif
      }
#endif
    }
  }
}
