#pragma once
// Deterministic randomness for the synthetic world: splitmix64 streams and hash-based value
// noise. Every frame seeds its own stream from (seed, set, drive, frame), so output does not
// depend on thread scheduling; std distributions are avoided (their output is not portable).
#include <cmath>
#include <cstdint>

namespace heatnet::synth {

inline uint64_t mix(uint64_t a, uint64_t b) {
  uint64_t z = a * 0x9E3779B97F4A7C15ull + b + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

struct Rng {
  uint64_t s;
  explicit Rng(uint64_t seed) : s(seed) {}
  uint64_t next() { return s = mix(s, 0x2545F4914F6CDD1Dull); }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  int integer(int lo, int hi) { return lo + int(next() % uint64_t(hi - lo + 1)); }  // inclusive
  bool chance(double p) { return uniform() < p; }
  double normal() {  // Box-Muller
    double u = uniform(), v = uniform();
    return std::sqrt(-2.0 * std::log(u + 1e-300)) * std::cos(6.283185307179586 * v);
  }
};

// A float in [0, 1) from integer coordinates.
inline float hash01(int64_t x, int64_t y, uint64_t seed) {
  return float(mix(mix(seed, uint64_t(x)), uint64_t(y)) >> 40) * (1.0f / 16777216.0f);
}

// Smooth value noise in [0, 1).
inline float value_noise(float x, float y, uint64_t seed) {
  float fx = std::floor(x), fy = std::floor(y);
  int64_t ix = int64_t(fx), iy = int64_t(fy);
  float tx = x - fx, ty = y - fy;
  tx = tx * tx * (3 - 2 * tx);
  ty = ty * ty * (3 - 2 * ty);
  float a = hash01(ix, iy, seed), b = hash01(ix + 1, iy, seed), c = hash01(ix, iy + 1, seed), d = hash01(ix + 1, iy + 1, seed);
  return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

// Three octaves, in [0, 1).
inline float fbm(float x, float y, uint64_t seed) {
  return 0.5f * value_noise(x, y, seed) + 0.3f * value_noise(2.03f * x, 2.03f * y, seed + 1) +
         0.2f * value_noise(4.1f * x, 4.1f * y, seed + 2);
}

}  // namespace heatnet::synth
