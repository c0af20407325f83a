// Elementwise kernels built twice: scalar (one float a lane) and, with -DVEC4, four
// consecutive floats a lane through vec4 loads, which llvmpipe issues as one 16-byte access
// instead of four scalarised ones. ELEM is the per-lane type, LANES its width; POSITIVE(v)
// is the per-component v > 0 that mix() accepts as a selector for either width.
#ifndef HN_LANES_GLSL
#define HN_LANES_GLSL
#ifdef VEC4
#define ELEM vec4
#define LANES 4u
#define POSITIVE(v) greaterThan(v, vec4(0.0))
#else
#define ELEM float
#define LANES 1u
#define POSITIVE(v) ((v) > 0.0)
#endif
#endif
