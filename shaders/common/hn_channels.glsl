// Per-pixel channel loops over an (N, C, inner) float32 layout: one invocation owns one
// (n, s) pixel (or, in the QUAD variants, four consecutive ones as vec4s with stride inner / 4)
// and walks its C channels with stride `inner`. A macro keeps the buffer name
// free (GLSL functions cannot take unsized buffer arrays).
#ifndef HN_CHANNELS_GLSL
#define HN_CHANNELS_GLSL
// First element of pixel `pix` (= n * inner + s) in a tensor with C channels.
#define hn_pixel_base(pix, C, inner) (((pix) / (inner)) * (C) * (inner) + ((pix) % (inner)))
// m = max over channels; lse = m + log(sum exp(x - m)): the numerically stable log-sum-exp.
#define hn_channel_max(buf, base, C, inner, m) \
  { m = buf[base]; for (uint c_ = 1; c_ < (C); ++c_) m = max(m, buf[(base) + c_ * (inner)]); }
// The accumulator type: float, or vec4 for the QUAD variants (four consecutive pixels a lane).
#ifndef HN_REAL
#define HN_REAL float
#endif
#define hn_channel_expsum(buf, base, C, inner, m, s) \
  { s = HN_REAL(0.0); for (uint c_ = 0; c_ < (C); ++c_) s += exp(buf[(base) + c_ * (inner)] - (m)); }
#endif
