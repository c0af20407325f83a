#version 450
#extension GL_GOOGLE_include_directive : require
// Bilinear resize forward (upsampling rows), first of two separable passes: for every input
// row h, t[plane][h][ow] = b0 x[h][w0] + b1 x[h][w1], the forward's `top`/`bot` row terms, so
// the second pass gives the one-pass kernel's bits. A lane makes four consecutive output
// columns (rows of t padded to OW4, a multiple of 4) as one vec4 store: grid x = column quad,
// y = input row, z = plane, 8 quads by 8 planes a group.
#include "bilinear_common.glsl"
layout(local_size_x = 8, local_size_y = 1, local_size_z = 8) in;
layout(std430, binding = 0) readonly buffer X { float x[]; };
layout(std430, binding = 1) writeonly buffer T { vec4 t[]; };

float row_term(uint xr, uint ow) {
  uint w0, w1;
  float b0, b1;
  source_taps(pc.rw, ow, pc.W, w0, w1, b0, b1);
  return b0 * x[xr + w0] + b1 * x[xr + w1];
}

void main() {
  uint q = gl_GlobalInvocationID.x, h = gl_GlobalInvocationID.y, plane = gl_GlobalInvocationID.z;
  const uint OW4 = (pc.OW + 3u) / 4u;
  if (q >= OW4 || plane >= pc.count) return;  // count: planes in this dispatch
  uint xr = pc.in_off + (plane * pc.H + h) * pc.W, ow = 4u * q, last = pc.OW - 1u;
  // Columns past the row's end (padding) repeat the last one: defined, never read.
  t[pc.out_off / 4u + (plane * pc.H + h) * OW4 + q] =
      vec4(row_term(xr, ow), row_term(xr, min(ow + 1u, last)), row_term(xr, min(ow + 2u, last)),
           row_term(xr, min(ow + 3u, last)));
}
