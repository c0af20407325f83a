#pragma once
// Checks for op tests: seeded random inputs, relative L2 error against a double-precision
// reference, and central finite differences of a reference function.
#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <vector>

namespace heatnet::test {

inline std::vector<float> random_floats(size_t n, uint32_t seed, float lo = -1.0f, float hi = 1.0f) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> dist(lo, hi);
  std::vector<float> out(n);
  for (auto& v : out) v = dist(rng);
  return out;
}

inline std::vector<double> to_double(const std::vector<float>& v) { return {v.begin(), v.end()}; }

// ||got - want|| / max(||want||, tiny); NaN anywhere in `got` gives +inf (an unwritten output).
inline double rel_l2(const std::vector<float>& got, const std::vector<double>& want) {
  if (got.size() != want.size()) return INFINITY;
  double num = 0, den = 0;
  for (size_t i = 0; i < got.size(); ++i) {
    if (!std::isfinite(got[i])) return INFINITY;
    double d = double(got[i]) - want[i];
    num += d * d;
    den += want[i] * want[i];
  }
  return std::sqrt(num) / std::max(std::sqrt(den), 1e-30);
}

// d(sum_j w_j f(x)_j)/dx_i by central differences: checks a reference backward pass.
// `f` maps inputs to outputs; `w` weights the outputs (the upstream gradient).
inline std::vector<double> finite_difference_grad(const std::function<std::vector<double>(const std::vector<double>&)>& f,
                                                  std::vector<double> x, const std::vector<double>& w,
                                                  double eps = 1e-6) {
  std::vector<double> g(x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    double keep = x[i];
    x[i] = keep + eps;
    auto up = f(x);
    x[i] = keep - eps;
    auto down = f(x);
    x[i] = keep;
    double s = 0;
    for (size_t j = 0; j < up.size(); ++j) s += w[j] * (up[j] - down[j]);
    g[i] = s / (2 * eps);
  }
  return g;
}

inline double rel_l2(const std::vector<double>& got, const std::vector<double>& want) {
  double num = 0, den = 0;
  for (size_t i = 0; i < got.size(); ++i) {
    num += (got[i] - want[i]) * (got[i] - want[i]);
    den += want[i] * want[i];
  }
  return std::sqrt(num) / std::max(std::sqrt(den), 1e-30);
}

}  // namespace heatnet::test
