// safetensors: round trips, the dtypes PyTorch writes, and a clear error for each kind of
// malformed file.
#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "heatnet/error.hpp"
#include "heatnet/io/safetensors.hpp"

using namespace heatnet;
using namespace heatnet::io;
using Catch::Matchers::Contains;

namespace {

// A file assembled by hand, as another writer would produce it.
std::vector<std::byte> raw_file(const std::string& header, const std::vector<uint8_t>& data) {
  std::vector<std::byte> out(8 + header.size() + data.size());
  uint64_t n = header.size();
  std::memcpy(out.data(), &n, 8);
  std::memcpy(out.data() + 8, header.data(), header.size());
  if (!data.empty()) std::memcpy(out.data() + 8 + header.size(), data.data(), data.size());
  return out;
}

std::vector<uint8_t> le16(std::initializer_list<uint16_t> v) {
  std::vector<uint8_t> out;
  for (uint16_t x : v) out.push_back(uint8_t(x & 0xff)), out.push_back(uint8_t(x >> 8));
  return out;
}

}  // namespace

TEST_CASE("safetensors round trips names, shapes, values and metadata through a file") {
  SafetensorsFile f;
  f.tensors["layer1.0.conv1.weight"] = StoredTensor::from_float({2, 1, 3, 3}, std::vector<float>(18, 0.5f));
  f.tensors["bn1.num_batches_tracked"] = StoredTensor::from_int64({}, {12345678901ll});
  std::vector<float> odd{1.5f, -2.25f, 1e-30f, 3e30f, -0.0f};
  f.tensors["a"] = StoredTensor::from_float({5}, odd);
  f.metadata["format"] = "pt";
  auto path = std::filesystem::temp_directory_path() / "heatnet_st_roundtrip.safetensors";
  write_safetensors(path, f);
  SafetensorsFile g = read_safetensors(path);
  REQUIRE(g.tensors.size() == 3);
  CHECK(g.metadata.at("format") == "pt");
  CHECK(g.tensors.at("layer1.0.conv1.weight").shape == std::vector<int64_t>{2, 1, 3, 3});
  CHECK(g.tensors.at("bn1.num_batches_tracked").to_int64() == std::vector<int64_t>{12345678901ll});
  auto back = g.tensors.at("a").to_float();
  for (size_t i = 0; i < odd.size(); ++i) CHECK(std::memcmp(&back[i], &odd[i], 4) == 0);
  // The header is padded to 8 bytes so the data starts aligned.
  std::ifstream in(path, std::ios::binary);
  uint64_t n = 0;
  in.read(reinterpret_cast<char*>(&n), 8);
  CHECK(n % 8 == 0);
  std::filesystem::remove(path);
}

TEST_CASE("F16 and BF16 convert exactly to float32, I64 to integers") {
  // F16: 1.0 = 0x3C00, -2.0 = 0xC000, 65504 = 0x7BFF, smallest subnormal 0x0001 = 2^-24.
  // BF16: 1.0 = 0x3F80, -0.5 = 0xBF00.
  std::string header =
      R"({"h":{"dtype":"F16","shape":[4],"data_offsets":[0,8]},)"
      R"("b":{"dtype":"BF16","shape":[2],"data_offsets":[8,12]},)"
      R"("i":{"dtype":"I64","shape":[1],"data_offsets":[12,20]}})";
  auto data = le16({0x3C00, 0xC000, 0x7BFF, 0x0001, 0x3F80, 0xBF00});
  for (uint8_t b : {0x07, 0, 0, 0, 0, 0, 0, 0}) data.push_back(b);
  SafetensorsFile f = parse_safetensors(raw_file(header, data), "mixed.safetensors");
  CHECK(f.tensors.at("h").to_float() == std::vector<float>{1.0f, -2.0f, 65504.0f, std::ldexp(1.0f, -24)});
  CHECK(f.tensors.at("b").to_float() == std::vector<float>{1.0f, -0.5f});
  CHECK(f.tensors.at("i").to_int64() == std::vector<int64_t>{7});
}

TEST_CASE("malformed safetensors files are refused with the file name and the problem") {
  REQUIRE_THROWS_WITH(parse_safetensors({std::byte{1}, std::byte{2}}, "bad.safetensors"), Contains("shorter"));
  auto valid = raw_file(R"({"x":{"dtype":"F32","shape":[2],"data_offsets":[0,8]}})", std::vector<uint8_t>(8, 0));
  std::vector<std::byte> too_long = valid;
  uint64_t big = 1000;
  std::memcpy(too_long.data(), &big, 8);
  REQUIRE_THROWS_WITH(parse_safetensors(too_long, "bad.safetensors"), Contains("runs past the end"));
  REQUIRE_THROWS_WITH(parse_safetensors(raw_file("{not json", {}), "bad.safetensors"),
                      Contains("bad.safetensors: header is not valid JSON"));
  REQUIRE_THROWS_WITH(parse_safetensors(raw_file(R"({"x":{"dtype":"C64","shape":[1],"data_offsets":[0,8]}})",
                                                 std::vector<uint8_t>(8)), "bad.safetensors"),
                      Contains("unsupported dtype"));
  REQUIRE_THROWS_WITH(parse_safetensors(raw_file(R"({"x":{"dtype":"F32","shape":[3],"data_offsets":[0,8]}})",
                                                 std::vector<uint8_t>(8)), "bad.safetensors"),
                      Contains("need 12"));
  REQUIRE_THROWS_WITH(parse_safetensors(raw_file(R"({"x":{"dtype":"F32","shape":[2],"data_offsets":[0,16]}})",
                                                 std::vector<uint8_t>(8)), "bad.safetensors"),
                      Contains("outside"));
  REQUIRE_THROWS_WITH(parse_safetensors(raw_file(R"({"x":{"dtype":"F32","shape":[1],"data_offsets":[0,4]},"y":{"dtype":"F32","shape":[1],"data_offsets":[0,4]}})",
                                                 std::vector<uint8_t>(4)), "bad.safetensors"),
                      Contains("overlap"));
  REQUIRE_THROWS_WITH(parse_safetensors(raw_file(R"({"x":{"dtype":"F32","shape":[1],"data_offsets":[0,4]}})",
                                                 std::vector<uint8_t>(12)), "bad.safetensors"),
                      Contains("trailing"));
  REQUIRE_THROWS_WITH(read_safetensors("/nonexistent/w.safetensors"), Contains("/nonexistent/w.safetensors"));
}
