// The push-constant block every conv2d shader shares (mirrored by ConvPush in
// src/ops/conv2d_internal.hpp). Sizes are always the forward convolution's: x is N,C,H,W,
// w is K,C,R,S, y is N,K,P,Q, whichever tensor a kernel reads or writes. off0..off3 are
// element offsets into bindings 0..3, because a binding starts at an aligned byte offset
// (batch chunks, tensor slices) that may lie before the tensor's first element.
#ifndef HN_CONV_PUSH_GLSL
#define HN_CONV_PUSH_GLSL
layout(push_constant) uniform ConvPush {
  uint N, C, H, W;    // N: batch images in this dispatch
  uint K, P, Q, R;
  uint S;
  int sh, sw, ph, pw, dh, dw;
  uint off0, off1, off2, off3;
  uint cols;          // packed weights: row length (multiple of 8); GEMM: column count
  uint split_rows;    // wgrad: (n, p) output rows per split
  uint splits;        // wgrad: number of splits
  uint has_bias;
  uint count;         // elements, for 1-D kernels
} pc;
#endif
