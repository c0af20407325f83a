// Push constants shared by the pooling kernels: `count` items in this chunk of planes,
// element offsets into the bound windows, input H x W, output OH x OW, and for max pooling
// the kernel, stride, padding and dilation.
#ifndef POOL_PUSH_GLSL
#define POOL_PUSH_GLSL
layout(push_constant) uniform Push {
  uint count, in_off, out_off, idx_off;
  uint H, W, OH, OW;
  uint kh, kw, sh, sw;
  uint ph, pw, dh, dw;
} pc;
#endif
