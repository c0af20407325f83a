#version 450
#extension GL_GOOGLE_include_directive : require
// 1-D correlation along x (or -DAXIS_Y along y) of every plane, with -DADJOINT its transpose.
// One invocation per element. Border codes: 0 zero, 1 replicate, 2 reflect-101 (folded until
// inside, as cv::borderInterpolate). The adjoint gathers: an input p receives k[t] g[q] for
// every output q and tap t with map(q + t - r) == p; the in-range taps give q = p - t + r
// directly, and only pixels within r of a border can receive folded taps, so those loop over
// the border outputs. Each sum runs in a fixed order, so results are deterministic.
#include "hn_index.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Src { float src[]; };
layout(std430, binding = 1) readonly buffer Taps { float k[]; };
layout(std430, binding = 2) writeonly buffer Dst { float dst[]; };
layout(push_constant) uniform Push { uint W; uint H; uint count; int radius; uint border; } pc;

// Where index j of a line of length L reads from; -1 for a zero border outside.
int border_map(int j, int L) {
  if (j >= 0 && j < L) return j;
  if (pc.border == 0u) return -1;
  if (pc.border == 1u) return j < 0 ? 0 : L - 1;
  if (L == 1) return 0;
  while (j < 0 || j >= L) j = j < 0 ? -j : 2 * L - 2 - j;
  return j;
}

void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  uint x = i % pc.W, y = (i / pc.W) % pc.H;
  uint plane = i - y * pc.W - x;
#ifdef AXIS_Y
  int pos = int(y), L = int(pc.H), stride = int(pc.W);
  uint line = plane + x;
#else
  int pos = int(x), L = int(pc.W), stride = 1;
  uint line = plane + y * pc.W;
#endif
  int r = pc.radius;
  float acc = 0.0;
#ifndef ADJOINT
  if (pos >= r && pos + r < L) {  // every tap inside: no border map (most pixels; no divergence)
    uint at = line + uint((pos - r) * stride);
    for (int t = 0; t <= 2 * r; ++t, at += uint(stride)) acc += k[t] * src[at];
  } else {
    for (int t = -r; t <= r; ++t) {
      int j = border_map(pos + t, L);
      if (j >= 0) acc += k[t + r] * src[line + uint(j * stride)];
    }
  }
#else
  for (int t = -r; t <= r; ++t) {
    int q = pos - t;
    if (q >= 0 && q < L) acc += k[t + r] * src[line + uint(q * stride)];
  }
  if (pc.border != 0u) {
    if (pos <= r) {
      for (int q = 0; q < min(r, L); ++q)
        for (int t = -r; t < -q; ++t)
          if (border_map(q + t, L) == pos) acc += k[t + r] * src[line + uint(q * stride)];
    }
    if (pos >= L - 1 - r) {
      for (int q = max(L - r, 0); q < L; ++q)
        for (int t = L - q; t <= r; ++t)
          if (border_map(q + t, L) == pos) acc += k[t + r] * src[line + uint(q * stride)];
    }
  }
#endif
  dst[i] = acc;
}
