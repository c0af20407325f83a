// Bad checkpoints: every kind of damage gives one InputError naming the file and, where there
// is one, the tensor; and a mutation loop over a valid file (bit flips, truncation, splices,
// edited header lengths and numbers) never gets anything but a clean parse or an InputError.
// Run under HEATNET_SANITIZE=ON to check memory safety; HEATNET_FUZZ_ITERATIONS=N runs longer.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

#include "heatnet/error.hpp"
#include "heatnet/io/safetensors.hpp"
#include "heatnet/nn/checkpoint.hpp"
#include "heatnet/nn/layers.hpp"
#include "io/safetensors_mutator.hpp"
#include "io/temp_dir.hpp"

using namespace heatnet;
using namespace heatnet::io;
using Catch::Matchers::Contains;

namespace {

std::vector<std::byte> file_of(const std::string& header, size_t data_bytes, uint64_t header_len = ~0ull) {
  std::vector<std::byte> out(8 + header.size() + data_bytes, std::byte{0});
  uint64_t n = header_len == ~0ull ? header.size() : header_len;
  std::memcpy(out.data(), &n, 8);
  std::memcpy(out.data() + 8, header.data(), header.size());
  return out;
}

std::string refusal(const std::vector<std::byte>& f) {
  try {
    parse_safetensors(f, "w.safetensors");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST_CASE("each kind of damaged safetensors file is named with its tensor") {
  const std::string two = R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]},"b":{"dtype":"F32","shape":[1],"data_offsets":[8,12]}})";
  auto good = file_of(two, 12);
  CHECK(refusal(good) == "(accepted)");
  // Truncated: the data ends early; the tensor that runs past it is named.
  auto truncated = good;
  truncated.resize(truncated.size() - 3);
  CHECK_THAT(refusal(truncated), Contains("w.safetensors: tensor 'b'") && Contains("outside the 9-byte data"));
  // Truncated inside the header, and a header length beyond the file.
  auto cut_header = good;
  cut_header.resize(20);
  CHECK_THAT(refusal(cut_header), Contains("w.safetensors: header length") && Contains("runs past the end"));
  CHECK_THAT(refusal(file_of(two, 12, 1ull << 62)), Contains("not plausible"));
  CHECK_THAT(refusal({}), Contains("w.safetensors") && Contains("shorter"));
  // Overlap and out of range name both tensors / the tensor.
  CHECK_THAT(refusal(file_of(R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]},"b":{"dtype":"F32","shape":[1],"data_offsets":[4,8]}})", 8)),
             Contains("tensor 'b'") && Contains("overlap tensor 'a'"));
  CHECK_THAT(refusal(file_of(R"({"a":{"dtype":"F32","shape":[1],"data_offsets":[8,12]}})", 12)),
             Contains("gap in the data before tensor 'a'"));
  CHECK_THAT(refusal(file_of(R"({"a":{"dtype":"F32","shape":[1],"data_offsets":[4,0]}})", 4)),
             Contains("tensor 'a' data_offsets [4, 0] outside"));
  CHECK_THAT(refusal(file_of(R"({"a":{"dtype":"F32","shape":[1],"data_offsets":[-4,0]}})", 4)),
             Contains("tensor 'a' data_offsets is not [begin, end]"));
  CHECK_THAT(refusal(file_of(R"({"a":{"dtype":"F32","shape":[1],"data_offsets":[0,18446744073709551615]}})", 4)),
             Contains("tensor 'a'") && Contains("outside"));
  // Unknown dtype, bad and overflowing shapes.
  CHECK_THAT(refusal(file_of(R"({"a":{"dtype":"F8_E4M3","shape":[1],"data_offsets":[0,1]}})", 1)),
             Contains("tensor 'a' has unsupported dtype \"F8_E4M3\""));
  CHECK_THAT(refusal(file_of(R"({"a":{"dtype":"F32","shape":[-1],"data_offsets":[0,4]}})", 4)),
             Contains("tensor 'a' has a bad dimension -1"));
  CHECK_THAT(refusal(file_of(R"({"a":{"dtype":"F32","shape":[4294967296,4294967296,16],"data_offsets":[0,4]}})", 4)),
             Contains("tensor 'a' has shape") && Contains("more elements"));
  CHECK_THAT(refusal(file_of(R"({"a":{"dtype":"F32","shape":[4294967296,4294967296,0],"data_offsets":[0,0]}})", 0)),
             Contains("(accepted)"));
  CHECK_THAT(refusal(file_of(R"({"a":{"dtype":"F32","shape":"2","data_offsets":[0,8]}})", 8)),
             Contains("tensor 'a' shape is not an array"));
  CHECK_THAT(refusal(file_of(R"({"a":{"dtype":"F32","data_offsets":[0,8]}})", 8)), Contains("tensor 'a' lacks"));
  CHECK_THAT(refusal(file_of(R"([1,2])", 0)), Contains("not a JSON object"));
  CHECK_THAT(refusal(file_of(R"({"__metadata__":{"k":1}})", 0)), Contains("__metadata__ value for 'k'"));
}

TEST_CASE("a checkpoint with a wrong shape names the file and the key") {
  test::TempDir dir("bad-ckpt");
  nn::Init init;
  nn::Conv2dOptions o;
  o.in = 2, o.out = 3, o.kernel = 3, o.bias = true;
  nn::Conv2d conv(o, init);
  SafetensorsFile f;
  f.tensors["weight"] = StoredTensor::from_float({3, 2, 1, 1}, std::vector<float>(6, 1.0f));
  f.tensors["bias"] = StoredTensor::from_float({3}, {1, 2, 3});
  auto path = dir.path / "conv.safetensors";
  write_safetensors(path, f);
  CHECK_THROWS_WITH(nn::load_checkpoint(conv, path),
                    Contains(path.string()) && Contains("mis-shaped (weight (file [3, 2, 1, 1]") && Contains("model [3, 2, 3, 3]"));
}

TEST_CASE("mutated safetensors files parse or are refused, never anything else") {
  const std::vector<std::byte> base = test::mutation_base();
  REQUIRE(parse_safetensors(base, "base").tensors.size() == 4);
  const char* env = std::getenv("HEATNET_FUZZ_ITERATIONS");
  const long iterations = env ? std::atol(env) : 20000;
  std::mt19937_64 rng(12345);
  long accepted = 0, refused = 0;
  for (long it = 0; it < iterations; ++it) {
    std::string problem;
    bool ok = test::parse_mutant(test::mutate(base, rng), problem);
    INFO(problem);
    if (ok) ++accepted;
    else {
      REQUIRE(problem.rfind("mutant: ", 0) == 0);
      ++refused;
    }
  }
  INFO("accepted " << accepted << ", refused " << refused);
  CHECK(accepted + refused == iterations);
  CHECK(refused > iterations / 2);
  CHECK(accepted > 0);
}
