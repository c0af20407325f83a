#version 450
#extension GL_GOOGLE_include_directive : require
// Max pooling 3x3, stride 2, padding 1 backward when the input width is a multiple of 8 and
// every window starts on a vec4: a lane owns input rows 2r, 2r+1 and columns 8q .. 8q+7 and
// reads the outputs that can choose them (rows r, r+1; columns 4q .. 4q+4) as four vec4 loads
// a row. Each input sums dy over those outputs that chose it in output row-major order, the
// order of max_backward.comp, so the sums are its bits.
#include "pool_push.glsl"
// 8 columns (one SIMD row of llvmpipe) by 8 planes a group: rows are often only a few vec4s
// wide, and 64 lanes along them left most of a group idle.
layout(local_size_x = 8, local_size_y = 1, local_size_z = 8) in;
#ifdef TEXEL
// -DTEXEL: dy and the indices through rgba32f / rgba32i storage texel views
// (ops/texel_input.hpp: llvmpipe inlines imageLoad), the same values.
layout(rgba32f, binding = 0) readonly uniform imageBuffer dy_t;
layout(rgba32i, binding = 1) readonly uniform iimageBuffer idx_t;
#define DY4(i) imageLoad(dy_t, int(i))
#define IDX4(i) imageLoad(idx_t, int(i))
#else
layout(std430, binding = 0) readonly buffer DY { vec4 dy[]; };
layout(std430, binding = 1) readonly buffer I { ivec4 idx[]; };
#define DY4(i) dy[i]
#define IDX4(i) idx[i]
#endif
layout(std430, binding = 2) writeonly buffer DX { vec4 dx[]; };

// One output row's candidates for the eight inputs: columns 4q .. 4q+3 and 4q+4 (-1 where absent).
struct Row {
  ivec4 i;
  int ie;
  vec4 d;
  float de;
};

Row load_row(uint plane, int oh, uint q) {
  Row r;
  r.i = ivec4(-1), r.ie = -1, r.d = vec4(0.0), r.de = 0.0;
  if (oh >= int(pc.OH)) return r;
  const uint OW4 = pc.OW / 4u;
  uint o = (plane * pc.OH + uint(oh)) * OW4 + q;
  r.i = IDX4(pc.idx_off / 4u + o);
  r.d = DY4(pc.in_off / 4u + o);
  if (q + 1u < OW4) {
    r.ie = IDX4(pc.idx_off / 4u + o + 1u).x;
    r.de = DY4(pc.in_off / 4u + o + 1u).x;
  }
  return r;
}

void add(inout float s, int chosen, float g, int me) {
  if (chosen == me) s += g;
}

// Columns 8q+b of one input row from one output row, in ascending output column.
void gather(inout vec4 lo, inout vec4 hi, Row r, int me) {
  add(lo.x, r.i.x, r.d.x, me);
  add(lo.y, r.i.x, r.d.x, me + 1);
  add(lo.y, r.i.y, r.d.y, me + 1);
  add(lo.z, r.i.y, r.d.y, me + 2);
  add(lo.w, r.i.y, r.d.y, me + 3);
  add(lo.w, r.i.z, r.d.z, me + 3);
  add(hi.x, r.i.z, r.d.z, me + 4);
  add(hi.y, r.i.z, r.d.z, me + 5);
  add(hi.y, r.i.w, r.d.w, me + 5);
  add(hi.z, r.i.w, r.d.w, me + 6);
  add(hi.w, r.i.w, r.d.w, me + 7);
  add(hi.w, r.ie, r.de, me + 7);
}

void main() {
  uint q = gl_GlobalInvocationID.x, r = gl_GlobalInvocationID.y, plane = gl_GlobalInvocationID.z;
  const uint W4 = pc.W / 4u;
  if (q >= pc.OW / 4u || plane >= pc.count) return;  // count: planes in this dispatch
  Row r0 = load_row(plane, int(r), q), r1 = load_row(plane, int(r) + 1, q);
  uint ib = pc.out_off / 4u + plane * pc.H * W4 + 2u * q;
  int c = 8 * int(q);
  vec4 lo = vec4(0.0), hi = vec4(0.0);
  gather(lo, hi, r0, 2 * int(r) * int(pc.W) + c);  // input row 2r: output row r only
  dx[ib + 2u * r * W4] = lo;
  dx[ib + 2u * r * W4 + 1u] = hi;
  if (2u * r + 1u >= pc.H) return;
  int me = (2 * int(r) + 1) * int(pc.W) + c;  // input row 2r+1: output rows r, r+1
  lo = vec4(0.0), hi = vec4(0.0);
  gather(lo, hi, r0, me);
  gather(lo, hi, r1, me);
  dx[ib + (2u * r + 1u) * W4] = lo;
  dx[ib + (2u * r + 1u) * W4 + 1u] = hi;
}
