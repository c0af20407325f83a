// heatnet bench conv: forward, grad-input and grad-weight time and GFLOP/s of each conv2d
// path on a few standard layer shapes, beside the FMA peak of this device measured in the
// same run (shaders/conv2d/fma_peak.comp).
#include "bench_conv.hpp"
#include "bench_timing.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <ctime>
#include <utility>
#include <vector>

#include "heatnet/error.hpp"
#include "heatnet/gpu/device.hpp"
#include "heatnet/gpu/kernel.hpp"
#include "heatnet/gpu/stream.hpp"
#include "heatnet/io/atomic_file.hpp"
#include "heatnet/ops/conv2d.hpp"
#include "heatnet/tensor/tensor.hpp"

namespace heatnet::cli {
namespace {

struct FmaPush {
  uint32_t iters;
  float m, c;
};

// GFLOP per second (wall) and per CPU-second of independent vec4 FMA chains across 64K
// invocations.
std::pair<double, double> fma_peak_gflops(gpu::Device& dev) {
  gpu::Kernel& k = dev.kernels().get("conv2d/fma_peak");
  const uint32_t groups = 1024, iters = 256;
  Tensor out(dev, {int64_t(groups) * 64 * 4});
  Timing t = best_seconds(3, [&] {
    dev.stream().dispatch(k, {out.span()}, FmaPush{iters, 0.9999f, 1e-4f}, {groups, 1, 1});
    dev.stream().sync();
  });
  double flops = double(groups) * 64 * iters * 512;
  return {flops / t.wall / 1e9, flops / t.cpu / 1e9};
}

struct BenchShape {
  const char* name;
  Shape x, w;
  ops::Conv2dParams p;
};

}  // namespace

void add_bench_conv(CLI::App& bench) {
  auto* cmd = bench.add_subcommand("conv", "conv2d forward / grad-input / grad-weight GFLOP/s per path vs FMA peak");
  auto json_path = std::make_shared<std::string>();
  auto repeats = std::make_shared<int>(3);
  auto paths = std::make_shared<std::vector<std::string>>(std::vector<std::string>{"reference", "cpu-device", "gpu"});
  cmd->add_option("--json", *json_path, "Also write the results to this JSON file");
  cmd->add_option("--repeats", *repeats, "Timed runs per figure (best is reported)")->check(CLI::Range(1, 100));
  auto only = std::make_shared<std::string>();
  cmd->add_option("--only", *only, "Only shapes whose name contains this text (e.g. 3x3, 1x1, stem)");
  cmd->add_option("--paths", *paths, "Paths to measure: reference, cpu-device, gpu")
      ->check(CLI::IsMember({"reference", "cpu-device", "gpu"}));
  cmd->callback([=] {
    gpu::Device& dev = gpu::Device::global();
    gpu::Stream& stream = dev.stream();
    std::printf("device: %s (%s)\n", dev.profile().name.c_str(), dev.profile().driver.c_str());
    const bool cpu = dev.profile().is_cpu;
    const auto [peak, peak_cpu] = fma_peak_gflops(dev);
    std::printf("FMA peak (fma_peak shader)  %8.1f GFLOP/s", peak);
    if (cpu) std::printf("  (%.1f GFLOP per CPU-second)", peak_cpu);
    std::printf("\n");
    if (cpu) std::printf("cpu%%: work per CPU-second as a share of the FMA loop's: steady when other jobs share the cores\n");
    const std::vector<BenchShape> shapes = {
        {"resnet 3x3 64->64, 1x64x64x128", {1, 64, 64, 128}, {64, 64, 3, 3}, {1, 1, 1, 1, 1, 1}},
        {"1x1 256->64, 1x256x64x128", {1, 256, 64, 128}, {64, 256, 1, 1}, {1, 1, 0, 0, 1, 1}},
        {"stem 7x7/2 3->64, 1x3x256x512", {1, 3, 256, 512}, {64, 3, 7, 7}, {2, 2, 3, 3, 1, 1}},
    };
    nlohmann::json results = nlohmann::json::array();
    for (const auto& sh : shapes) {
      if (std::string(sh.name).find(*only) == std::string::npos) continue;
      Tensor x = Tensor::full(sh.x, 0.5f), w = Tensor::full(sh.w, 0.01f), b = Tensor::full({sh.w[0]}, 0.1f);
      Tensor y = ops::conv2d(x, w, &b, sh.p);
      Tensor dy = Tensor::full(y.shape(), 1.0f);
      const double flops = ops::conv2d_flops(sh.x, sh.w, sh.p);
      std::printf("\n%s  (%.2f GFLOP per pass)\n", sh.name, flops / 1e9);
      for (const auto& pname : *paths) {
        ops::ConvPath path = pname == "reference" ? ops::ConvPath::Reference
                             : pname == "cpu-device" ? ops::ConvPath::CpuDevice
                                                     : ops::ConvPath::Gpu;
        int reps = path == ops::ConvPath::Reference ? 1 : *repeats;  // the oracle is slow
        struct Pass {
          const char* name;
          std::function<void()> run;
        };
        const Pass passes[] = {
            {"forward", [&] { (void)ops::conv2d(x, w, &b, sh.p, path); stream.sync(); }},
            {"grad-input", [&] { (void)ops::conv2d_backward(dy, x, w, true, false, false, sh.p, path); stream.sync(); }},
            {"grad-weight", [&] { (void)ops::conv2d_backward(dy, x, w, false, true, false, sh.p, path); stream.sync(); }},
        };
        for (const Pass& pass : passes) {
          Timing t = best_seconds(reps, pass.run);
          double gf = flops / t.wall / 1e9, gf_cpu = flops / t.cpu / 1e9;
          std::printf("  %-10s %-11s %9.2f ms %8.2f GFLOP/s  %5.1f%% of peak", pname.c_str(), pass.name, t.wall * 1e3,
                      gf, 100 * gf / peak);
          if (cpu) std::printf("  cpu%% %5.1f", 100 * gf_cpu / peak_cpu);
          std::printf("\n");
          results.push_back({{"shape", sh.name}, {"x", sh.x}, {"w", sh.w}, {"path", pname}, {"pass", pass.name},
                             {"ms", t.wall * 1e3}, {"gflops", gf}, {"fraction_of_peak", gf / peak},
                             {"cpu_seconds", t.cpu}, {"fraction_of_peak_per_cpu_second", gf_cpu / peak_cpu}});
        }
      }
    }
    if (!json_path->empty()) {
      nlohmann::json j = {{"device", dev.profile().name}, {"driver", dev.profile().driver},
                          {"fma_peak_gflops", peak}, {"fma_peak_gflops_per_cpu_second", peak_cpu},
                          {"results", results}};
      io::write_atomic(*json_path, j.dump(2) + "\n");
    }
  });
}

}  // namespace heatnet::cli
