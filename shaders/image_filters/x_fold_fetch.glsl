// Vec4 qv of a row of pc.W4 vec4s starting at base, as pc.border extends it (border_map.glsl:
// one fold), for filter_x_quads.comp's border blocks and pad_x_quads.comp. Needs LD(i).
#include "border_map.glsl"
// Element j (0..7) of the pair a, b.
float pick(vec4 a, vec4 b, int j) {
  const vec4 v = j < 4 ? a : b;
  const int e = j & 3;
  return e == 0 ? v.x : (e == 1 ? v.y : (e == 2 ? v.z : v.w));
}
// The four columns fold to four consecutive ones (or one, replicated, or none, zero) within two
// neighbouring vec4s, so two vec4 loads and selects serve every case without a branch: llvmpipe
// would run both sides of one.
vec4 fetch(uint base, int qv) {
  const int W = 4 * int(pc.W4);
  ivec4 m;
  [[unroll]] for (int e = 0; e < 4; ++e) m[e] = border_map(4 * qv + e, W);
  const int a = max(min(m.x, m.w), 0) / 4, b = min(a + 1, int(pc.W4) - 1);
  const vec4 va = LD(base + uint(a)), vb = LD(base + uint(b));
  vec4 v;
  [[unroll]] for (int e = 0; e < 4; ++e) v[e] = m[e] < 0 ? 0.0 : pick(va, vb, m[e] - 4 * a);
  return v;
}
