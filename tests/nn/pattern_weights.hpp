#pragma once
// The deterministic weight pattern of tools/heatnet_torch.py (pattern_tensor): every entry of
// a state dict is a function of its name and element index, computed bit for bit alike here
// and in NumPy (each value is one float32 rounding or exact), so golden files for
// heatnet-r50 need not carry its 217 MB of weights.
#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "heatnet/nn/module.hpp"

namespace heatnet::test {

inline uint64_t fnv1a64(const std::string& s) {
  uint64_t h = 0xCBF29CE484222325ull;
  for (unsigned char c : s) h = (h ^ c) * 0x100000001B3ull;
  return h;
}

// A float32 in [-1, 1), a multiple of 2^-23: the top 24 bits of splitmix64's finaliser.
inline float pattern_uniform(uint64_t name_hash, uint64_t index) {
  uint64_t x = name_hash ^ (index * 0x9E3779B97F4A7C15ull);
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  x ^= x >> 31;
  return static_cast<float>(x >> 40) / static_cast<float>(1 << 23) - 1.0f;
}

// The pattern's value of every parameter and buffer of `module`, as a StateDict to load.
inline nn::StateDict pattern_state(nn::Module& module) {
  nn::StateDict current = module.state_dict();
  std::set<std::string> names;
  for (const auto& [name, t] : current) names.insert(name);
  nn::StateDict out;
  for (const auto& [name, t] : current) {
    size_t dot = name.rfind('.');
    std::string base = dot == std::string::npos ? "" : name.substr(0, dot);
    std::string leaf = dot == std::string::npos ? name : name.substr(dot + 1);
    bool bn = names.count(base.empty() ? "running_mean" : base + ".running_mean") > 0;
    if (leaf == "num_batches_tracked") {
      out[name] = Tensor::zeros(t.shape(), t.dtype());
      continue;
    }
    const Shape& s = t.shape();
    uint64_t h = fnv1a64(name);
    std::vector<float> v(static_cast<size_t>(t.numel()));
    float scale = 0;
    if (s.size() == 4) scale = static_cast<float>(std::sqrt(6.0 / static_cast<double>(s[1] * s[2] * s[3])));
    for (size_t i = 0; i < v.size(); ++i) {
      float u = pattern_uniform(h, i);
      if (s.size() == 4) v[i] = u * scale;
      else if (bn && (leaf == "weight" || leaf == "running_var")) v[i] = 1.0f + 0.25f * u;
      else if (bn) v[i] = 0.1f * u;  // bias, running_mean
      else if (leaf == "weight") v[i] = 0.25f + 0.0625f * u;  // PReLU
      else v[i] = 0.1f * u;  // conv bias
    }
    out[name] = Tensor::from<float>(s, v);
  }
  return out;
}

}  // namespace heatnet::test
