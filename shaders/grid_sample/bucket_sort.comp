#version 450
#extension GL_GOOGLE_include_directive : require
// Sorts each input pixel's key list ascending (insertion sort: lists hold a few entries),
// so the gather sums in an order that does not depend on atomic scheduling.
#include "hn_index.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Offset { uint offset[]; };
layout(std430, binding = 1) buffer Keys { uint keys[]; };
layout(push_constant) uniform Push { uint T; } pc;
void main() {
  uint t = hn_global_index();
  if (t >= pc.T) return;
  uint begin = offset[t], end = offset[t + 1u];
  for (uint j = begin + 1u; j < end; ++j) {
    uint key = keys[j];
    uint m = j;
    while (m > begin && keys[m - 1u] > key) {
      keys[m] = keys[m - 1u];
      --m;
    }
    keys[m] = key;
  }
}
