#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// CPU-device (lavapipe) implicit GEMM for the forward pass and, with DGRAD, grad-input as a
// transposed gather. No shared memory (llvmpipe scalarises per-lane shared loads): each
// invocation owns 4 consecutive output columns (one vec4) of TK output channels and keeps
// TK vec4 accumulators in registers. Operands come through uniform texel buffers: the
// gathered tensor as R32F (4 fetches per tap), the packed weights (pack_weights.comp) as
// RGBA32F, one vec4 per 4 channels; every lane of a workgroup shares the channel block, so
// weight fetches repeat across lanes and stay in cache.
//   forward:    y[n,k,p,q]  = sum_{c,r,s} x[n,c,p*sh-ph+r*dh, q*sw-pw+s*dw] * w[k,c,r,s]
//   grad-input: dx[n,c,h,v] = sum_{k,r,s} dy[n,k,(h+ph-r*dh)/sh, (v+pw-s*dw)/sw] * w[k,c,r,s]
//               over the (r, s) whose division is exact and in range.
#include "conv_push.glsl"
#ifndef TK
#define TK 8
#endif
layout(local_size_x = 64) in;
layout(binding = 0) uniform samplerBuffer src;  // x (forward) or dy (grad-input)
layout(binding = 1) uniform samplerBuffer wpk;  // packed weights, last row = bias
layout(std430, binding = 2) writeonly buffer Out { float o[]; };
#ifdef DGRAD
#define GCH pc.K  // channels, height, width of the gathered tensor
#define GH pc.P
#define GW pc.Q
#define OCH pc.C  // ... and of the written one
#define OHT pc.H
#define OWD pc.W
#else
#define GCH pc.C
#define GH pc.H
#define GW pc.W
#define OCH pc.K
#define OHT pc.P
#define OWD pc.Q
#endif
void main() {
  uint ow4 = (OWD + 3u) / 4u;
  uint cell = gl_GlobalInvocationID.x;  // (n, oh, 4-column group)
  if (cell >= pc.N * OHT * ow4) return;
  uint ox = (cell % ow4) * 4u, oy = (cell / ow4) % OHT, n = cell / (ow4 * OHT);
  uint oc0 = gl_WorkGroupID.y * TK;
  uint rows = GCH * pc.R * pc.S, colv = pc.cols / 4u, wrow = oc0 / 4u;
  vec4 acc[TK];
  [[unroll]] for (int j = 0; j < TK / 4; j++) {
    vec4 b = texelFetch(wpk, int(rows * colv + wrow + j));
    acc[4 * j + 0] = vec4(b.x);
    acc[4 * j + 1] = vec4(b.y);
    acc[4 * j + 2] = vec4(b.z);
    acc[4 * j + 3] = vec4(b.w);
  }
  uint tap = 0u;
  for (uint ci = 0; ci < GCH; ++ci) {
    uint plane = pc.off0 + (n * GCH + ci) * GH * GW;
    for (uint r = 0; r < pc.R; ++r) {
#ifdef DGRAD
      int yn = int(oy) + pc.ph - int(r) * pc.dh;
      int gy = yn / pc.sh;
      bool row_ok = yn >= 0 && gy * pc.sh == yn && gy < int(GH);
#else
      int gy = int(oy) * pc.sh - pc.ph + int(r) * pc.dh;
      bool row_ok = gy >= 0 && gy < int(GH);
#endif
      uint row_base = plane + uint(max(gy, 0)) * GW;
      for (uint s = 0; s < pc.S; ++s, ++tap) {
        vec4 v;
        [[unroll]] for (int j = 0; j < 4; j++) {
#ifdef DGRAD
          int xn = int(ox) + j + pc.pw - int(s) * pc.dw;
          int gx = xn / pc.sw;
          bool ok = row_ok && xn >= 0 && gx * pc.sw == xn && gx < int(GW);
#else
          int gx = (int(ox) + j) * pc.sw - pc.pw + int(s) * pc.dw;
          bool ok = row_ok && gx >= 0 && gx < int(GW);
#endif
          float t = texelFetch(src, int(ok ? row_base + uint(gx) : pc.off0)).x;
          v[j] = ok ? t : 0.0;
        }
        uint wi = tap * colv + wrow;
        [[unroll]] for (int j = 0; j < TK / 4; j++) {
          vec4 wv = texelFetch(wpk, int(wi + j));
          acc[4 * j + 0] += v * wv.x;
          acc[4 * j + 1] += v * wv.y;
          acc[4 * j + 2] += v * wv.z;
          acc[4 * j + 3] += v * wv.w;
        }
      }
    }
  }
  uint plane_o = OHT * OWD;
  [[unroll]] for (int j = 0; j < TK; j++) {
    uint oc = oc0 + j;
    if (oc >= OCH) break;
    uint base = pc.off2 + (n * OCH + oc) * plane_o + oy * OWD + ox;
    [[unroll]] for (int e = 0; e < 4; e++)
      if (ox + e < OWD) o[base + e] = acc[j][e];
  }
}
