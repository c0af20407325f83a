#version 450
#extension GL_GOOGLE_include_directive : require
// Max pooling 3x3, stride 2, padding 1 (the ResNet stem) when the input width is a multiple
// of 8 and every window starts on a vec4: four consecutive outputs a lane from three vec4
// loads a row (input columns 8q-1 .. 8q+7). llvmpipe pays about the same for a vec4 load as
// for a scalar one, so this is 11 memory accesses for four outputs instead of 44. The taps,
// their order and the update rule are max_forward.comp's, so results and indices are too.
#include "pool_push.glsl"
// 8 columns (one SIMD row of llvmpipe) by 8 planes a group: rows are often only a few vec4s
// wide, and 64 lanes along them left most of a group idle.
layout(local_size_x = 8, local_size_y = 1, local_size_z = 8) in;
// -DTEXEL: read through an rgba32f storage texel buffer (ops/texel_input.hpp: llvmpipe
// inlines imageLoad), the same values.
#ifdef TEXEL
layout(rgba32f, binding = 0) readonly uniform imageBuffer x_t;
#define X4(i) imageLoad(x_t, int(i))
#else
layout(std430, binding = 0) readonly buffer X { vec4 x[]; };
#define X4(i) x[i]
#endif
layout(std430, binding = 1) writeonly buffer Y { vec4 y[]; };
layout(std430, binding = 2) writeonly buffer I { ivec4 idx[]; };

void take(inout float best, inout int bi, float v, int at) {
  if (bi < 0 || v > best || isnan(v)) {
    best = v;
    bi = at;
  }
}

void main() {
  uint q = gl_GlobalInvocationID.x, oh = gl_GlobalInvocationID.y, plane = gl_GlobalInvocationID.z;
  const uint W4 = pc.W / 4u, OW4 = pc.OW / 4u;
  if (q >= OW4 || plane >= pc.count) return;  // count: planes in this dispatch
  const float ninf = uintBitsToFloat(0xff800000u);
  vec4 best = vec4(ninf);
  ivec4 bi = ivec4(-1);
  const int c = 8 * int(q);  // input column of output 4q's centre tap
  for (int a = 0; a < 3; ++a) {
    int ih = 2 * int(oh) - 1 + a;
    if (ih < 0 || ih >= int(pc.H)) continue;
    uint row = (pc.in_off / 4u) + (plane * pc.H + uint(ih)) * W4 + 2u * q;
    vec4 L = q > 0u ? X4(row - 1u) : vec4(ninf), M = X4(row), R = X4(row + 1u);
    int at = ih * int(pc.W) + c;
    if (q > 0u) take(best.x, bi.x, L.w, at - 1);
    take(best.x, bi.x, M.x, at);
    take(best.x, bi.x, M.y, at + 1);
    take(best.y, bi.y, M.y, at + 1);
    take(best.y, bi.y, M.z, at + 2);
    take(best.y, bi.y, M.w, at + 3);
    take(best.z, bi.z, M.w, at + 3);
    take(best.z, bi.z, R.x, at + 4);
    take(best.z, bi.z, R.y, at + 5);
    take(best.w, bi.w, R.y, at + 5);
    take(best.w, bi.w, R.z, at + 6);
    take(best.w, bi.w, R.w, at + 7);
  }
  uint o = (pc.out_off / 4u) + (plane * pc.OH + oh) * OW4 + q;
  y[o] = best;
  idx[(pc.idx_off / 4u) + (plane * pc.OH + oh) * OW4 + q] = bi;
}
