// A sanitizer harness for the safetensors parser (no libFuzzer needed): mutates a valid file
// (tests/io/safetensors_mutator.hpp) for a given number of seconds and checks every result is
// a clean parse or an InputError. Build and run with ASan + UBSan:
//   g++ -std=c++20 -O1 -g -fsanitize=address,undefined -fno-sanitize-recover=all -Iinclude -Itests \
//       src/io/safetensors.cpp src/io/atomic_file.cpp tools/fuzz_safetensors.cpp -o fuzz_safetensors
//   ./fuzz_safetensors 180 [seed]
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "io/safetensors_mutator.hpp"

int main(int argc, char** argv) {
  double seconds = argc > 1 ? std::atof(argv[1]) : 60;
  std::mt19937_64 rng(argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1);
  const auto base = heatnet::test::mutation_base();
  const auto start = std::chrono::steady_clock::now();
  long accepted = 0, refused = 0;
  std::string problem;
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < seconds) {
    for (int i = 0; i < 1000; ++i) {
      auto m = heatnet::test::mutate(base, rng);
      if (heatnet::test::parse_mutant(m, problem)) ++accepted;
      else ++refused;
    }
  }
  std::printf("fuzz_safetensors: %ld mutants in %.0f s: %ld accepted, %ld refused with InputError, no crash\n",
              accepted + refused, seconds, accepted, refused);
  return 0;
}
