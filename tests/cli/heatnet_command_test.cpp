// The `heatnet` executable: help, version, exit codes, and the JSON of devices and bench.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/run_command.hpp"

using heatnet::test::run_command;
using Catch::Matchers::Contains;
static const std::string kHeatnet = HEATNET_CLI;

TEST_CASE("--help and --version exit 0") {
  auto help = run_command(kHeatnet + " --help");
  CHECK(help.status == 0);
  CHECK_THAT(help.output, Contains("devices") && Contains("bench"));
  auto version = run_command(kHeatnet + " --version");
  CHECK(version.status == 0);
  CHECK_THAT(version.output, Contains("heatnet 0."));
  CHECK(run_command(kHeatnet + " bench runtime --help").status == 0);
}

TEST_CASE("bad usage exits 2 with one line naming the problem") {
  auto none = run_command(kHeatnet);
  CHECK(none.status == 2);
  auto unknown = run_command(kHeatnet + " frobnicate");
  CHECK(unknown.status == 2);
  CHECK_THAT(unknown.output, Contains("unknown command 'frobnicate'"));
  auto range = run_command(kHeatnet + " bench runtime --mib 0");
  CHECK(range.status == 2);
  CHECK_THAT(range.output, Contains("--mib"));
  CHECK(std::count(range.output.begin(), range.output.end(), '\n') == 1);
}

TEST_CASE("a missing device gives one line and exit 1") {
  auto r = run_command("VK_ICD_FILENAMES=/nonexistent.json HEATNET_VALIDATE=0 " + kHeatnet + " bench runtime");
  CHECK(r.status == 1);
  CHECK_THAT(r.output, Contains("heatnet: error:") && Contains("Vulkan"));
  auto pick = run_command("HEATNET_DEVICE=no-such-gpu " + kHeatnet + " bench runtime");
  CHECK(pick.status == 1);
  CHECK_THAT(pick.output, Contains("HEATNET_DEVICE=no-such-gpu"));
}

TEST_CASE("devices --json lists every device with its limits") {
  auto r = run_command(kHeatnet + " devices --json");
  REQUIRE(r.status == 0);
  auto j = nlohmann::json::parse(r.output);
  REQUIRE(j.is_array());
  REQUIRE_FALSE(j.empty());
  for (const char* key : {"name", "type", "driver", "memory_bytes", "subgroup_size", "shared_memory_bytes",
                          "max_storage_range_bytes", "features"})
    CHECK(j[0].contains(key));
}

TEST_CASE("bench runtime writes its figures to JSON atomically") {
  auto path = std::filesystem::temp_directory_path() / "heatnet_bench_runtime_test.json";
  std::filesystem::remove(path);
  auto r = run_command(kHeatnet + " bench runtime --mib 4 --dispatches 50 --json " + path.string());
  REQUIRE(r.status == 0);
  std::ifstream in(path);
  auto j = nlohmann::json::parse(in);
  CHECK(j["bare_dispatch_us"].get<double>() > 0);
  CHECK(j["stream_dispatch_us"].get<double>() > 0);
  CHECK(j["memcpy_gbs"].get<double>() > 0);
  CHECK(j["shader_copy_gbs"].get<double>() > 0);
  for (const auto& e : std::filesystem::directory_iterator(path.parent_path()))
    CHECK_THAT(e.path().filename().string(), !Contains("heatnet_bench_runtime_test.json.tmp"));
  std::filesystem::remove(path);
}

TEST_CASE("bench kernels measures its peaks and the kernels --only selects") {
  auto path = std::filesystem::temp_directory_path() / "heatnet_bench_kernels_test.json";
  std::filesystem::remove(path);
  auto r = run_command(kHeatnet + " bench kernels --only softmax --repeats 1 --json " + path.string());
  REQUIRE(r.status == 0);
  CHECK_THAT(r.output, Contains("FMA peak") && Contains("copy bandwidth") && Contains("softmax channels"));
  std::ifstream in(path);
  auto j = nlohmann::json::parse(in);
  CHECK(j["fma_peak_gflops"].get<double>() > 0);
  CHECK(j["copy_gbs"].get<double>() > 0);
  REQUIRE(j["results"].size() == 2);  // softmax and log-softmax; no conv shape matches
  for (const auto& row : j["results"]) {
    CHECK_THAT(row["kernel"].get<std::string>(), Contains("softmax"));
    CHECK(row["gbs"].get<double>() > 0);
  }
  std::filesystem::remove(path);
}

TEST_CASE("bench kernels rates a kernel by the longer of its byte and FLOP bounds") {
  auto path = std::filesystem::temp_directory_path() / "heatnet_bench_kernels_roofline_test.json";
  std::filesystem::remove(path);
  auto r = run_command(kHeatnet + " bench kernels --only \"51 taps\" --repeats 1 --json " + path.string());
  REQUIRE(r.status == 0);
  std::ifstream in(path);
  auto j = nlohmann::json::parse(in);
  // The copy reference is the better of the storage-buffer and texel-view copies.
  CHECK(j["copy_gbs_per_cpu_second"].get<double>() >= j["storage_copy_gbs_per_cpu_second"].get<double>());
  REQUIRE(j["results"].size() == 1);
  const auto& row = j["results"][0];
  // 51 multiply-adds an output along each axis, 2 FLOPs each, over the 4x3x256x512 image.
  CHECK(row["flops"].get<double>() == 2.0 * 102 * 4 * 3 * 256 * 512);
  CHECK(row["gflops"].get<double>() > 0);
  const bool cpu = j["rated_per_cpu_second"].get<bool>();
  const double fma = cpu ? j["fma_peak_gflops_per_cpu_second"].get<double>() : j["fma_peak_gflops"].get<double>();
  const double bw = cpu ? j["copy_gbs_per_cpu_second"].get<double>() : j["copy_gbs"].get<double>();
  const bool compute = row["flops"].get<double>() / fma >= row["bytes"].get<double>() / bw;
  CHECK(row["bound"].get<std::string>() == (compute ? "compute" : "memory"));
  CHECK_THAT(r.output, Contains(compute ? "of peak" : "of copy"));
  std::filesystem::remove(path);
}
