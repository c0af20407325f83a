// Push constants of the shifted-pack kernels (pack_shift, pack_taps, cpu_direct,
// cpu_wgrad_x), mirrored by TapPush in src/ops/conv2d_internal.hpp. The convolution is
// described as the kernels see it: a source of C channels of H x W (x for the forward,
// dy for grad-input), K output channels of P x Q, taps R x S. The shifted pack holds, for
// each column tap s, the source rows the taps read, columns already strided and shifted:
//   xs[n][c][s][row][q] = src[n][c][row - ph][q*sw + s*dw - pw]   (zero outside),
// c < Cp (C rounded up to 4), row < Hp, q < 4*Q4v (Q rounded up to 4). The S copies of a
// channel lie together, so one channel's taps stay in cache; with S = 1 and no padding or
// stride it is the source itself.
#ifndef HN_TAP_PUSH_GLSL
#define HN_TAP_PUSH_GLSL
layout(push_constant) uniform TapPush {
  uint N, C, Cp, H, W, Hp;
  uint K, P, Q, Q4v, R, S;
  int sh, sw, dh, dw, ph, pw;
  uint off0, off1, off2;  // element offsets into bindings 0, 1, 2
  uint cols;              // packed weights: vec4s per row
  uint split_rows;        // grad-weight: (n, p) rows per split; cpu_direct RAW_W: bias offset
  uint flags;             // pack_taps: 1 = has bias, 2 = grad-input (flipped, transposed)
} pc;
#endif
