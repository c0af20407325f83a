#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// CPU-device (lavapipe) implicit GEMM for the forward pass and, with DGRAD, grad-input as a
// transposed gather. No shared memory (llvmpipe scalarises per-lane shared loads): each
// invocation owns 4 output columns (one vec4) of TK output channels and keeps TK vec4
// accumulators in registers. Operands come through texel buffers: the gathered
// tensor as R32F (4 fetches per tap and channel), the packed weights (pack_weights.comp) as
// RGBA32F, one vec4 per 4 channels; all lanes of a workgroup share the channel block, so
// weight fetches repeat across lanes and stay in cache. Taps are the outer loops, so the
// bounds checks run once per tap and the channel loop inside only steps addresses.
//   forward:    y[n,k,p,q]  = sum_{c,r,s} x[n,c,p*sh-ph+r*dh, q*sw-pw+s*dw] * w[k,c,r,s]
//   grad-input: dx[n,c,h,v] = sum_{k,r,s} dy[n,k,(h+ph-r*dh)/sh, (v+pw-s*dw)/sw] * w[k,c,r,s]
//               over the taps whose division is exact. Workgroup z is the output phase
//               (h % sh, v % sw): within one phase a tap is exact for every pixel or none,
//               so inexact taps are skipped whole and each kept tap is a stride-1 gather.
#include "conv_push.glsl"
#ifndef TK
#define TK 8
#endif
layout(local_size_x = 64) in;
// Storage texel buffers read with imageLoad, which llvmpipe inlines (its texelFetch on float
// formats is an out-of-line call that clobbers every vector register).
#ifdef VEC
layout(rgba32f, binding = 0) readonly uniform imageBuffer src;  // x (forward) or dy (grad-input)
#else
layout(r32f, binding = 0) readonly uniform imageBuffer src;
#endif
layout(rgba32f, binding = 1) readonly uniform imageBuffer wpk;  // packed weights, last row = bias
layout(std430, binding = 2) writeonly buffer Out { float o[]; };

int floor_div(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

void main() {
#ifdef DGRAD
  const uint gch = pc.K, gh = pc.P, gw = pc.Q, och = pc.C, oh = pc.H, ow = pc.W;
  const uint phy = gl_WorkGroupID.z / uint(pc.sw), phx = gl_WorkGroupID.z % uint(pc.sw);
  // This phase's output rows h = phy + sh*my and columns v = phx + sw*mx.
  const uint ny = phy < oh ? (oh - phy + uint(pc.sh) - 1u) / uint(pc.sh) : 0u;
  const uint nx = phx < ow ? (ow - phx + uint(pc.sw) - 1u) / uint(pc.sw) : 0u;
#else
  const uint gch = pc.C, gh = pc.H, gw = pc.W, och = pc.K, oh = pc.P, ow = pc.Q;
  const uint ny = oh, nx = ow;
#endif
  const uint nx4 = (nx + 3u) / 4u;
  const uint cell = gl_GlobalInvocationID.x;  // (n, my, 4-column group)
  if (cell >= pc.N * ny * nx4) return;
  const uint mx = (cell % nx4) * 4u, my = (cell / nx4) % ny, n = cell / (nx4 * ny);
  const uint oc0 = gl_WorkGroupID.y * TK;
  const uint rs = pc.R * pc.S, colv = pc.cols / 4u, wrow = oc0 / 4u, plane = gh * gw;
  const uint src_img = pc.off0 + n * gch * plane;

  vec4 acc[TK];
  // acc[c] += v * (weight of output channel oc0 + c), TK/4 weight vec4s per tap and channel.
#define ACCUMULATE(v)                                 \
  [[unroll]] for (int j = 0; j < TK / 4; j++) {       \
    vec4 wv = imageLoad(wpk, int(wi + j));           \
    acc[4 * j + 0] += (v) * wv.x;                     \
    acc[4 * j + 1] += (v) * wv.y;                     \
    acc[4 * j + 2] += (v) * wv.z;                     \
    acc[4 * j + 3] += (v) * wv.w;                     \
  }
  [[unroll]] for (int j = 0; j < TK / 4; j++) {
    vec4 b = imageLoad(wpk, int(gch * rs * colv + wrow + j));
    acc[4 * j + 0] = vec4(b.x);
    acc[4 * j + 1] = vec4(b.y);
    acc[4 * j + 2] = vec4(b.z);
    acc[4 * j + 3] = vec4(b.w);
  }
  for (uint r = 0; r < pc.R; ++r) {
#ifdef DGRAD
    int ty = int(phy) + pc.ph - int(r) * pc.dh;
    if (floor_div(ty, pc.sh) * pc.sh != ty) continue;  // inexact for the whole phase
    int gy = int(my) + floor_div(ty, pc.sh);
#else
    int gy = int(my) * pc.sh - pc.ph + int(r) * pc.dh;
#endif
    bool row_ok = gy >= 0 && gy < int(gh);
    for (uint s = 0; s < pc.S; ++s) {
#ifdef DGRAD
      int tx = int(phx) + pc.pw - int(s) * pc.dw;
      if (floor_div(tx, pc.sw) * pc.sw != tx) continue;
      int gx0 = int(mx) + floor_div(tx, pc.sw), step = 1;
#else
      int gx0 = int(mx) * pc.sw - pc.pw + int(s) * pc.dw, step = pc.sw;
#endif
      uint wi = (r * pc.S + s) * colv + wrow;
#ifdef VEC
      // The 4 columns are contiguous (step 1) and rows start on a vec4 (width % 4 == 0), so
      // they are one vec4 when aligned and two otherwise; the misalignment m is the same for
      // every lane, so one of four loops runs. Indices are clamped into the binding (masked
      // lanes read anything valid).
      const int m = gx0 & 3, last = imageSize(src) - 1;
      bvec4 ok;
      [[unroll]] for (int j = 0; j < 4; j++) ok[j] = row_ok && gx0 + j >= 0 && gx0 + j < int(gw);
      int ia = (int(src_img) + clamp(gy, 0, int(gh) - 1) * int(gw) + gx0 - m) / 4;  // may be -1
      const int plane4 = int(plane / 4u);
#define CHANNEL_LOOP(COMBINE)                                            \
      for (uint ci = 0; ci < gch; ++ci, ia += plane4, wi += rs * colv) { \
        vec4 a = imageLoad(src, clamp(ia, 0, last));                    \
        vec4 b = imageLoad(src, clamp(ia + 1, 0, last));                \
        vec4 v = mix(vec4(0.0), COMBINE, ok);                            \
        ACCUMULATE(v)                                                    \
      }
      if (m == 0) CHANNEL_LOOP(a)
      else if (m == 1) CHANNEL_LOOP(vec4(a.yzw, b.x))
      else if (m == 2) CHANNEL_LOOP(vec4(a.zw, b.xy))
      else CHANNEL_LOOP(vec4(a.w, b.xyz))
#else
      // Per column: where channel 0 is read, and whether the position is inside the input
      // (outside, a valid address is read and the value replaced by zero).
      uint a[4];
      bvec4 ok;
      [[unroll]] for (int j = 0; j < 4; j++) {
        int gx = gx0 + j * step;
        ok[j] = row_ok && gx >= 0 && gx < int(gw);
        a[j] = ok[j] ? src_img + uint(gy) * gw + uint(gx) : src_img;
      }
      for (uint ci = 0; ci < gch; ++ci, wi += rs * colv) {
        vec4 v = vec4(imageLoad(src, int(a[0])).x, imageLoad(src, int(a[1])).x, imageLoad(src, int(a[2])).x,
                      imageLoad(src, int(a[3])).x);
        v = mix(vec4(0.0), v, ok);
        ACCUMULATE(v)
        [[unroll]] for (int j = 0; j < 4; j++) a[j] += plane;
      }
#endif
    }
  }
#ifdef DGRAD
  const uint y = phy + uint(pc.sh) * my, x0 = phx + uint(pc.sw) * mx, xstep = uint(pc.sw);
#else
  const uint y = my, x0 = mx, xstep = 1u;
#endif
  [[unroll]] for (int j = 0; j < TK; j++) {
    uint oc = oc0 + j;
    if (oc >= och) break;
    uint base = pc.off2 + ((n * och + oc) * oh + y) * ow + x0;
    [[unroll]] for (int e = 0; e < 4; e++)
      if (mx + e < nx) o[base + e * xstep] = acc[j][e];
  }
}
