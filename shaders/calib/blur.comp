#version 450
#extension GL_GOOGLE_include_directive : require
// The loss's Gaussian along x (or -DAXIS_Y along y) of every image plane, zero border:
// out(p) = sum_{t=-r..r} w[t + r] in(p + t). The taps are symmetric and the border is zero, so
// this is its own adjoint (the backward pass runs the same kernel).
// Each invocation computes OUT consecutive outputs along the axis from one sliding pass over
// OUT + 2r inputs: on lavapipe a per-lane storage load costs about as much as all the taps it
// feeds, so this reads ~7 values per output instead of 51 (with the taps from exp() per load,
// the blur was most of a calibration iteration). The taps come zero-padded by OUT - 1 on each
// side (wpad[j] = w[j - OUT + 1]), so every (input, output) pair multiplies without a branch.
// With -DRADIUS=r the radius is a compile-time constant and both loops unroll: every tap index
// is then a constant, so the taps load once per invocation instead of once per multiply-add
// (the paper's 51 taps, r = 25, are compiled this way; other radii take the push constant).
#extension GL_EXT_control_flow_attributes : require
#include "hn_index.glsl"
#define OUT 8
layout(local_size_x = 64) in;
#ifdef TEXEL_SRC
// imageLoad on a storage texel buffer: llvmpipe inlines it as one vector gather, where a
// storage-buffer load is a scalar loop over the lanes (the blur's cost was its loads).
layout(r32f, binding = 0) readonly uniform imageBuffer src_img;
#define SRC(i) imageLoad(src_img, int(i)).x
#else
layout(std430, binding = 0) readonly buffer Src { float src[]; };
#define SRC(i) src[i]
#endif
layout(std430, binding = 1) writeonly buffer Dst { float dst[]; };
layout(std140, binding = 2) uniform Taps { vec4 w4[64]; };
#define WPAD(j) w4[(j) >> 2][(j) & 3]
// planes: images in the buffer; segments: ceil(L / OUT) along the axis.
layout(push_constant) uniform Push { uint W; uint H; uint planes; int radius; uint segments; } pc;

void main() {
  uint j = hn_global_index();
#ifdef AXIS_Y
  // Lanes run along x (contiguous loads); each covers OUT rows of one column.
  uint x = j % pc.W, rest = j / pc.W;
  uint seg = rest % pc.segments, plane = rest / pc.segments;
  int L = int(pc.H), stride = int(pc.W);
  uint base = plane * pc.W * pc.H + x;
#else
  uint rest = j / pc.segments, seg = j % pc.segments;  // rest = plane * H + row
  uint plane = rest / pc.H;
  int L = int(pc.W), stride = 1;
  uint base = rest * pc.W;
#endif
  if (plane >= pc.planes) return;
#ifdef RADIUS
  const int r = RADIUS;
#define UNROLL_TAPS [[unroll]]
#else
  const int r = pc.radius;
#define UNROLL_TAPS  // a loop over a push-constant count cannot unroll
#endif
  int p0 = int(seg) * OUT;
  float acc[OUT];
  for (int k = 0; k < OUT; ++k) acc[k] = 0.0;
  UNROLL_TAPS for (int t = 0; t < OUT + 2 * r; ++t) {
    int pos = p0 - r + t;
    float v = pos >= 0 && pos < L ? SRC(base + uint(pos * stride)) : 0.0;
    // Output p0 + k takes input p0 - r + t with tap w[t - k] = wpad[t - k + OUT - 1].
    [[unroll]] for (int k = 0; k < OUT; ++k) acc[k] += WPAD(t - k + OUT - 1) * v;
  }
  for (int k = 0; k < OUT; ++k)
    if (p0 + k < L) dst[base + uint((p0 + k) * stride)] = acc[k];
}
