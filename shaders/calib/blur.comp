#version 450
#extension GL_GOOGLE_include_directive : require
// The loss's Gaussian along x (or -DAXIS_Y along y) of every image plane, zero border:
// out(p) = sum_{t=-r..r} norm exp(-t^2 / (2 sigma^2)) in(p + t). The taps are symmetric and the
// border is zero, so this is its own adjoint (the backward pass runs the same kernel). Taps
// come from the formula, not a buffer: ops::filter1d records one fill per tap per call, which
// dominated a calibration iteration on lavapipe.
#include "hn_index.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Src { float src[]; };
layout(std430, binding = 1) writeonly buffer Dst { float dst[]; };
layout(push_constant) uniform Push { uint W; uint H; uint count; int radius; float inv_two_sigma2; float norm; } pc;

void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  int x = int(i % pc.W), y = int((i / pc.W) % pc.H);
#ifdef AXIS_Y
  int pos = y, L = int(pc.H), stride = int(pc.W);
#else
  int pos = x, L = int(pc.W), stride = 1;
#endif
  int lo = max(-pc.radius, -pos), hi = min(pc.radius, L - 1 - pos);
  float acc = 0.0;
  for (int t = lo; t <= hi; ++t) acc += exp(-float(t * t) * pc.inv_two_sigma2) * src[int(i) + t * stride];
  dst[i] = acc * pc.norm;
}
