#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Bilinear resize forward for an exact x2 (rw = rh = 0.5, align_corners off, W a multiple of 4;
// the host checks) with two output quads a lane: bilinear_forward_fused.comp's -DX2 arithmetic
// in its order (so its bits), but a lane makes output quads 2p and 2p + 1, whose taps lie in
// input vec4s p - 1, p and p + 1: three loads for both row terms instead of four, and the
// output rows' weights once for eight columns. Lanes: (input quad p, band of R output rows)
// flattened, quads fastest; z = plane (count planes from the windows' offsets).
#include "bilinear_common.glsl"
layout(local_size_x = 64) in;
// The input through an rgba32f storage texel buffer (ops/texel_input.hpp: llvmpipe inlines imageLoad).
layout(rgba32f, binding = 0) readonly uniform imageBuffer x_t;
layout(std430, binding = 1) writeonly buffer Y { vec4 y[]; };

float b0[8], b1[8];  // source_taps' weights of the lane's output columns 8p .. 8p + 7

// The row terms of quads 2p (te) and 2p + 1 (to) from input row `row`, as -DX2's row_term_x2:
// the even quad's window (p - 1).w, p.xyz, the odd one's p.yzw, (p + 1).x, clamped at the
// plane's edges; column 0 of quad 0 takes taps (1, 2) and the last column (2, 2) of its window.
void row_terms(uint row, uint p, out vec4 te, out vec4 to) {
  const uint W4 = pc.W / 4u;
  const vec4 vl = imageLoad(x_t, int(row + max(p, 1u) - 1u)), vb = imageLoad(x_t, int(row + p)),
             vr = imageLoad(x_t, int(row + min(p + 1u, W4 - 1u)));
  const vec4 ue = vec4(vl.w, vb.x, vb.y, vb.z), uo = vec4(vb.y, vb.z, vb.w, vr.x);
  const bool first = p == 0u, last = p == W4 - 1u;
  te[0] = b0[0] * (first ? ue[1] : ue[0]) + b1[0] * (first ? ue[2] : ue[1]);
  te[1] = b0[1] * ue[1] + b1[1] * ue[2];
  te[2] = b0[2] * ue[1] + b1[2] * ue[2];
  te[3] = b0[3] * ue[2] + b1[3] * ue[3];
  to[0] = b0[4] * uo[0] + b1[4] * uo[1];
  to[1] = b0[5] * uo[1] + b1[5] * uo[2];
  to[2] = b0[6] * uo[1] + b1[6] * uo[2];
  to[3] = b0[7] * uo[2] + b1[7] * (last ? uo[2] : uo[3]);
}

void main() {
  const uint W4 = pc.W / 4u, OW4 = pc.OW / 4u, bands = (pc.OH + R - 1u) / R;
  const uint i = gl_GlobalInvocationID.x, p = i % W4, band = i / W4, plane = gl_GlobalInvocationID.z;
  if (band >= bands || plane >= pc.count) return;
  [[unroll]] for (int c = 0; c < 8; ++c) {
    uint w0, w1;
    source_taps(pc.rw, 8u * p + uint(c), pc.W, w0, w1, b0[c], b1[c]);
  }
  const uint xp = pc.in_off / 4u + plane * pc.H * W4, yp = pc.out_off / 4u + plane * pc.OH * OW4 + 2u * p;
  const uint oh0 = band * R, oh1 = min(oh0 + R, pc.OH);
  // As -DX2: output rows 2m and 2m + 1 take row terms (m - 1, m) and (m, m + 1); row 0 (m, m + 1)
  // by selects, the last row's clamped next term is its own.
  vec4 Pe, Po, Ce, Co;
  row_terms(xp + (oh0 > 0u ? oh0 / 2u - 1u : 0u) * W4, p, Pe, Po);
  row_terms(xp + oh0 / 2u * W4, p, Ce, Co);
  for (uint m = oh0 / 2u; 2u * m < oh1; ++m) {  // oh0, oh1 even
    vec4 Ne, No;
    row_terms(xp + min(m + 1u, pc.H - 1u) * W4, p, Ne, No);
    uint h0, h1;
    float a0, a1;
    source_taps(pc.rh, 2u * m, pc.H, h0, h1, a0, a1);
    const bool first = m == 0u;
    const uint r0 = yp + 2u * m * OW4;
    y[r0] = a0 * (first ? Ce : Pe) + a1 * (first ? Ne : Ce);
    y[r0 + 1u] = a0 * (first ? Co : Po) + a1 * (first ? No : Co);
    source_taps(pc.rh, 2u * m + 1u, pc.H, h0, h1, a0, a1);
    y[r0 + OW4] = a0 * Ce + a1 * Ne;
    y[r0 + OW4 + 1u] = a0 * Co + a1 * No;
    Pe = Ce, Po = Co, Ce = Ne, Co = No;
  }
}
