// Outputs [lo, hi) along one axis whose source taps may reach input index `i`: a bound from
// the inverse map, widened by 2 and 3 (the kernels then check each with source_taps).
#ifndef BILINEAR_CANDIDATES_GLSL
#define BILINEAR_CANDIDATES_GLSL
#include "bilinear_common.glsl"
void candidates(float scale, uint i, uint out_size, out uint lo, out uint hi) {
  if (scale <= 0.0) {
    lo = 0u;
    hi = out_size;
    return;
  }
  float off = pc.align_corners != 0u ? 0.0 : 0.5;
  // Taps reach i when the source coordinate lies in [i - 1, i + 1].
  float a = (float(i) - 1.0 + off) / scale - off;
  float b = (float(i) + 1.0 + off) / scale - off;
  lo = uint(max(floor(a) - 2.0, 0.0));
  hi = uint(min(max(ceil(b) + 3.0, 0.0), float(out_size)));
}
#endif
