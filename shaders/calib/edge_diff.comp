#version 450
#extension GL_GOOGLE_include_directive : require
// Calibration loss, step 2: E = |grad R| - S with S the sampled thermal edge magnitude where
// the pixel is sampled; E = |grad R| (no thermal edge) where it has depth but is not sampled,
// so that moving RGB pixels out of the thermal image costs their edges instead of removing
// them from the loss; 0 without depth and on the one-pixel border (calib/loss.hpp).
#include "hn_index.glsl"
layout(local_size_x = 512) in;
layout(std430, binding = 0) readonly buffer Sampled { float s[]; };  // S, Su, Sv, M0 planes
layout(std430, binding = 1) readonly buffer RgbEdge { float redge[]; };
layout(std430, binding = 2) writeonly buffer E { float e[]; };
layout(push_constant) uniform Push { uint W; uint H; uint count; } pc;

void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  uint x = i % pc.W, y = (i / pc.W) % pc.H;
  float E = 0.0, m = s[3u * pc.count + i];
  if (x > 0u && x + 1u < pc.W && y > 0u && y + 1u < pc.H) E = m == 1.0 ? redge[i] - s[i] : (m > 0.0 ? redge[i] : 0.0);
  e[i] = E;
}
