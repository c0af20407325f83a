// PyTorch's upsample_bilinear2d source indexing (area_pixel_compute_source_index and
// guard_index_and_lambda): align_corners maps o -> scale * o; otherwise
// max(scale * (o + 0.5) - 0.5, 0). The neighbour is clamped at the last row.
#ifndef BILINEAR_COMMON_GLSL
#define BILINEAR_COMMON_GLSL
layout(push_constant) uniform Push {
  uint count, in_off, out_off, H, W, OH, OW, align_corners;
  float rh, rw;
} pc;

// i0, i1: the two source rows; l0, l1: their weights.
void source_taps(float scale, uint o, uint size, out uint i0, out uint i1, out float l0, out float l1) {
  float src = pc.align_corners != 0u ? scale * float(o) : max(scale * (float(o) + 0.5) - 0.5, 0.0);
  int f = min(int(floor(src)), int(size) - 1);
  f = max(f, 0);
  l1 = clamp(src - float(f), 0.0, 1.0);
  l0 = 1.0 - l1;
  i0 = uint(f);
  i1 = i0 + (i0 < size - 1u ? 1u : 0u);
}
#endif
