#pragma once
// Mutations of a safetensors file for the parser's robustness loop (tests/io and the
// sanitizer harness tools/fuzz_safetensors.cpp): bit flips, random bytes, truncation,
// edited header lengths, tokens and numbers spliced into the header, trailing bytes.
#include <algorithm>
#include <cstddef>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "heatnet/error.hpp"
#include "heatnet/io/safetensors.hpp"

namespace heatnet::test {

inline std::vector<std::byte> mutate(const std::vector<std::byte>& base, std::mt19937_64& rng) {
  auto pick = [&](size_t n) { return n ? size_t(rng() % n) : size_t(0); };
  static const char* const tokens[] = {"-1", "18446744073709551615", "9223372036854775808", "1e308", "0", "[]",
                                       "{}", "null", "\"F64\"", "\"BF16\"", "[0,0]", "4294967296", ",", "\"",
                                       "\\u0000", "[[[[[[[[", "1.5", "\"__metadata__\":{},"};
  auto bytes_of = [](const std::string& t) {
    std::vector<std::byte> b(t.size());
    std::memcpy(b.data(), t.data(), t.size());
    return b;
  };
  std::vector<std::byte> m = base;
  int edits = 1 + int(pick(4));
  for (int e = 0; e < edits; ++e) {
    switch (pick(7)) {
      case 0: if (!m.empty()) m[pick(m.size())] ^= std::byte(uint8_t(1u << pick(8))); break;
      case 1: m.resize(pick(m.size() + 1)); break;
      case 2: if (!m.empty()) m[pick(m.size())] = std::byte(uint8_t(rng() & 0xff)); break;
      case 3: {
        uint64_t len = 0;
        if (m.size() >= 8) std::memcpy(&len, m.data(), 8);
        const uint64_t choices[] = {0, len + 1, len - 1, len + 8, ~0ull, 1ull << 40, uint64_t(m.size())};
        uint64_t v = choices[pick(7)];
        if (m.size() >= 8) std::memcpy(m.data(), &v, 8);
        break;
      }
      case 4: {
        auto tb = bytes_of(tokens[pick(sizeof tokens / sizeof *tokens)]);
        size_t at = std::min(m.size(), 8 + pick(std::min<size_t>(m.size(), 300)));
        m.insert(m.begin() + long(at), tb.begin(), tb.end());
        break;
      }
      case 5: {
        std::string hs(reinterpret_cast<const char*>(m.data()), m.size());
        size_t p = hs.find_first_of("0123456789", std::min(hs.size(), 8 + pick(std::min<size_t>(hs.size(), 300))));
        if (p == std::string::npos) break;
        size_t q = hs.find_first_not_of("0123456789", p);
        if (q == std::string::npos) q = hs.size();
        auto nb = bytes_of(std::to_string(rng() % 3 == 0 ? rng() : rng() % 64));
        m.erase(m.begin() + long(p), m.begin() + long(q));
        m.insert(m.begin() + long(p), nb.begin(), nb.end());
        break;
      }
      case 6: m.insert(m.end(), pick(16), std::byte{0}); break;
    }
  }
  return m;
}

// true: parsed, and every tensor's bytes match its shape and convert; false: refused with an
// InputError (its message in `problem`). Any other exception propagates.
inline bool parse_mutant(const std::vector<std::byte>& m, std::string& problem) {
  try {
    io::SafetensorsFile r = io::parse_safetensors(m, "mutant");
    for (auto& [name, t] : r.tensors) {
      size_t width = t.type == io::StoredType::I64 ? 8
                     : t.type == io::StoredType::F16 || t.type == io::StoredType::BF16 ? 2
                     : t.type == io::StoredType::U8 ? 1 : 4;
      if (size_t(t.numel()) * width != t.bytes.size()) throw Error("accepted tensor '" + name + "' with wrong byte count");
      (void)t.to_float();
    }
    problem = "(accepted)";
    return true;
  } catch (const InputError& e) {
    problem = e.what();
    return false;
  }
}

// A valid file with several dtypes, metadata, a scalar and an empty tensor.
inline std::vector<std::byte> mutation_base() {
  io::SafetensorsFile f;
  f.metadata["format"] = "pt";
  f.tensors["layer1.0.conv1.weight"] = io::StoredTensor::from_float({2, 3}, {1, 2, 3, 4, 5, 6});
  f.tensors["bn.num_batches_tracked"] = io::StoredTensor::from_int64({}, {9});
  f.tensors["empty"] = io::StoredTensor::from_float({0, 4}, {});
  io::StoredTensor h;
  h.type = io::StoredType::F16;
  h.shape = {3};
  h.bytes.assign(6, std::byte{0x3c});
  f.tensors["half"] = h;
  return io::serialize_safetensors(f);
}

}  // namespace heatnet::test
