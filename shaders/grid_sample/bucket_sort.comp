#version 450
#extension GL_GOOGLE_include_directive : require
// Sorts each input pixel's key list ascending, so the gather sums in an order that does not
// depend on atomic scheduling. llvmpipe ends an invocation's loops after 65,535 iterations, so
// no invocation sorts a whole long list: invocation g handles keys [g * group, g * group + group)
// of the key array (owner[e] names the list of key e) and the host runs a bitonic merge sort in
// bounded steps (mode):
//   0 CHUNK: insertion-sort each aligned chunk of `chunk` keys of a list (<= chunk^2 / 2 trips);
//   1 FLIP:  compare i with 2d - 1 - i inside each block of 2d (merges two sorted blocks of d);
//   2 HALF:  compare i with i + d inside each block of 2d (bitonic half-cleaner).
// Keys past a list's end count as +infinity (their comparisons are skipped). Lists no longer
// than `gate` are already sorted at this step and are left alone. The merge steps (one
// exchange a key) take 4096 keys an invocation, the chunk sorts 256 (64 for chunks over 128):
// most steps find every list short and return at once, and llvmpipe's cost for those is per
// invocation.
#include "hn_index.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Offset { uint offset[]; };
layout(std430, binding = 1) readonly buffer Owner { uint owner[]; };
layout(std430, binding = 2) buffer Keys { uint keys[]; };
layout(std430, binding = 3) readonly buffer Longest { uint longest; };  // the longest list
layout(push_constant) uniform Push { uint T; uint mode; uint d; uint gate; uint chunk; uint group; } pc;

void exchange(uint a, uint b) {
  uint ka = keys[a], kb = keys[b];
  if (ka > kb) {
    keys[a] = kb;
    keys[b] = ka;
  }
}

void main() {
  if (longest <= pc.gate) return;  // every list is sorted at this step already
  uint g = hn_global_index();
  uint total = offset[pc.T];
  uint e0 = g * pc.group;
  if (e0 >= total) return;
  uint e1 = min(e0 + pc.group, total);
  for (uint e = e0; e < e1; ++e) {
    uint t = owner[e], begin = offset[t], len = offset[t + 1u] - begin, i = e - begin;
    if (len <= pc.gate) {  // sorted already: skip the rest of this list
      e = begin + len - 1u;
      continue;
    }
    if (pc.mode == 0u) {
      if (i % pc.chunk != 0u) {  // inside a chunk that starts before this invocation: on to the next
        e = begin + min((i / pc.chunk + 1u) * pc.chunk, len) - 1u;
        continue;
      }
      uint end = begin + min(i + pc.chunk, len);
      for (uint j = e + 1u; j < end; ++j) {
        uint key = keys[j];
        uint m = j;
        while (m > e && keys[m - 1u] > key) {
          keys[m] = keys[m - 1u];
          --m;
        }
        keys[m] = key;
      }
      e = end - 1u;  // the chunk is sorted: on to the next one (a loop trip a chunk, not a key)
    } else {
      uint r = i % (2u * pc.d);
      if (r >= pc.d) continue;
      uint j = pc.mode == 1u ? i - r + 2u * pc.d - 1u - r : i + pc.d;
      if (j < len) exchange(e, begin + j);
    }
  }
}
