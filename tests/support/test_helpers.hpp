#pragma once
// Small helpers shared by the test executables.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace heatnet::test {

// Deterministic bytes (xorshift) so every run checks the same pattern.
inline std::vector<std::byte> pattern_bytes(size_t n, uint32_t seed) {
  std::vector<std::byte> out(n);
  uint32_t x = seed * 2654435761u + 1;
  for (size_t i = 0; i < n; ++i) {
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    out[i] = std::byte(x & 0xff);
  }
  return out;
}

// Index of the first difference, or -1: compare big buffers with this, never with REQUIRE(a == b)
// (Catch would print every element of a failing comparison).
template <class T>
long long first_mismatch(const std::vector<T>& a, const std::vector<T>& b) {
  if (a.size() != b.size()) return 0;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i] != b[i]) return static_cast<long long>(i);
  return -1;
}

// Whether run() gives the same bits with the legacy switch `env` (a HEATNET_*_LEGACY read on
// every call) set and unset: a new kernel against the one it replaces.
template <class Run>
bool same_bits_as_legacy(const char* env, Run run) {
  setenv(env, "1", 1);
  const std::vector<float> legacy = run();
  unsetenv(env);
  const std::vector<float> now = run();
  return now.size() == legacy.size() && std::memcmp(now.data(), legacy.data(), now.size() * sizeof(float)) == 0;
}

}  // namespace heatnet::test
