// heatnet bench conv: forward, grad-input and grad-weight time and GFLOP/s of each conv2d
// path on the benchmark layer shapes, beside the FMA peak of this device measured in the
// same run (bench_peaks.hpp).
#include "bench_conv.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bench_timing.hpp"
#include "heatnet/gpu/device.hpp"
#include "heatnet/gpu/stream.hpp"
#include "heatnet/io/atomic_file.hpp"
#include "heatnet/ops/conv2d.hpp"
#include "heatnet/tensor/tensor.hpp"

namespace heatnet::cli {
namespace {

struct BenchShape {
  const char* name;
  int64_t C, K, kernel, H;  // square kernels and images
  ops::Conv2dParams p;
  bool grad_input;  // the stem's grad-input is never needed
};

const BenchShape kShapes[] = {
    {"conv 3x3 64->64 @64x64", 64, 64, 3, 64, {1, 1, 1, 1, 1, 1}, true},
    {"conv 3x3 128->128 @32x32", 128, 128, 3, 32, {1, 1, 1, 1, 1, 1}, true},
    {"conv 3x3 256->256 d2 @16x16", 256, 256, 3, 16, {1, 1, 2, 2, 2, 2}, true},
    {"conv 7x7/2 3->64 @128x128", 3, 64, 7, 128, {2, 2, 3, 3, 1, 1}, false},
    {"conv 1x1 512->128 @32x32", 512, 128, 1, 32, {1, 1, 0, 0, 1, 1}, true},
    {"conv 1x1 2048->2048 @8x8", 2048, 2048, 1, 8, {1, 1, 0, 0, 1, 1}, true},
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

// --against ENV: the pass timed with ENV=1 (an older kernel's switch) and without it, the two
// alternating run by run in this process, so both see the same minutes of the shared cores.
struct Against {
  double old_cpu, new_cpu;  // medians of CPU seconds
};
Against time_against(const std::string& spec, int repeats, const std::function<void()>& fn) {
  const size_t eq = spec.find('=');  // NAME or NAME=VALUE
  const std::string env = spec.substr(0, eq), value = eq == std::string::npos ? "1" : spec.substr(eq + 1);
  std::vector<double> olds, news;
  for (int r = -1; r < repeats; ++r) {  // r == -1: warm-up of both
    for (bool old : {true, false}) {
      if (old) setenv(env.c_str(), value.c_str(), 1);
      double c0 = cpu_seconds();
      fn();
      const double c = cpu_seconds() - c0;
      if (old) unsetenv(env.c_str());
      if (r >= 0) (old ? olds : news).push_back(c);
    }
  }
  return {median(olds), median(news)};
}

}  // namespace

void run_conv_benchmarks(gpu::Device& dev, const FmaPeak& peak, const std::vector<std::string>& paths,
                         const std::vector<int>& batches, const std::string& only, int repeats, nlohmann::json& results,
                         const std::string& against, const std::string& pass_only) {
  gpu::Stream& stream = dev.stream();
  const bool cpu = dev.profile().is_cpu;
  for (int n : batches) {
    for (const BenchShape& sh : kShapes) {
      const std::string name = std::string(sh.name) + " b" + std::to_string(n);
      if (name.find(only) == std::string::npos) continue;
      const Shape xs{n, sh.C, sh.H, sh.H}, ws{sh.K, sh.C, sh.kernel, sh.kernel};
      Tensor x = Tensor::full(xs, 0.5f), w = Tensor::full(ws, 0.01f), b = Tensor::full({sh.K}, 0.1f);
      Tensor y = ops::conv2d(x, w, &b, sh.p);
      Tensor dy = Tensor::full(y.shape(), 1.0f);
      const double flops = ops::conv2d_flops(xs, ws, sh.p);
      std::printf("\n%s  (%.3f GFLOP per pass)\n", name.c_str(), flops / 1e9);
      for (const auto& pname : paths) {
        ops::ConvPath path = pname == "reference"    ? ops::ConvPath::Reference
                             : pname == "cpu-device" ? ops::ConvPath::CpuDevice
                                                     : ops::ConvPath::Gpu;
        const int reps = path == ops::ConvPath::Reference ? 1 : repeats;  // the oracle is slow
        struct Pass {
          const char* name;
          std::function<void()> run;
        };
        std::vector<Pass> passes = {
            {"forward", [&] { (void)ops::conv2d(x, w, &b, sh.p, path); stream.sync(); }},
            {"grad-weight", [&] { (void)ops::conv2d_backward(dy, x, w, false, true, false, sh.p, path); stream.sync(); }},
        };
        if (sh.grad_input)
          passes.insert(passes.begin() + 1, {"grad-input", [&] {
                                               (void)ops::conv2d_backward(dy, x, w, true, false, false, sh.p, path);
                                               stream.sync();
                                             }});
        for (const Pass& pass : passes) {
          if (std::string(pass.name).find(pass_only) == std::string::npos) continue;
          if (!against.empty()) {
            const Against a = time_against(against, reps, pass.run);
            const double po = flops / a.old_cpu / 1e9 / peak.gflops_per_cpu_second;
            const double pn = flops / a.new_cpu / 1e9 / peak.gflops_per_cpu_second;
            std::printf("  %-10s %-11s cpu %8.2f -> %8.2f ms  cpu%% %5.1f -> %5.1f  (%.2fx)\n", pname.c_str(),
                        pass.name, a.old_cpu * 1e3, a.new_cpu * 1e3, 100 * po, 100 * pn, a.old_cpu / a.new_cpu);
            results.push_back({{"kernel", "conv2d"}, {"shape", name}, {"x", xs}, {"w", ws}, {"path", pname},
                               {"pass", pass.name}, {"against", against}, {"old_cpu_seconds", a.old_cpu},
                               {"cpu_seconds", a.new_cpu}, {"old_fraction_of_peak_per_cpu_second", po},
                               {"fraction_of_peak_per_cpu_second", pn}});
            continue;
          }
          Timing t = best_seconds(reps, pass.run);
          const double gf = flops / t.wall / 1e9, gf_cpu = flops / t.cpu / 1e9;
          std::printf("  %-10s %-11s %9.2f ms %8.2f GFLOP/s  %5.1f%% of peak", pname.c_str(), pass.name, t.wall * 1e3,
                      gf, 100 * gf / peak.gflops);
          if (cpu) std::printf("  cpu%% %5.1f", 100 * gf_cpu / peak.gflops_per_cpu_second);
          std::printf("\n");
          results.push_back({{"kernel", "conv2d"}, {"shape", name}, {"x", xs}, {"w", ws}, {"path", pname},
                             {"pass", pass.name}, {"ms", t.wall * 1e3}, {"gflops", gf},
                             {"fraction_of_peak", gf / peak.gflops}, {"cpu_seconds", t.cpu},
                             {"fraction_of_peak_per_cpu_second", gf_cpu / peak.gflops_per_cpu_second}});
        }
      }
    }
  }
}

void add_bench_conv(CLI::App& bench) {
  auto* cmd = bench.add_subcommand("conv", "conv2d forward / grad-input / grad-weight GFLOP/s per path vs FMA peak");
  auto json_path = std::make_shared<std::string>();
  auto repeats = std::make_shared<int>(3);
  auto paths = std::make_shared<std::vector<std::string>>(std::vector<std::string>{"cpu-device"});
  auto batches = std::make_shared<std::vector<int>>(std::vector<int>{4, 1});
  auto only = std::make_shared<std::string>();
  cmd->add_option("--json", *json_path, "Also write the results to this JSON file");
  cmd->add_option("--repeats", *repeats, "Timed runs per figure (best is reported)")->check(CLI::Range(1, 100));
  cmd->add_option("--only", *only, "Only shapes whose name contains this text (e.g. 3x3, 1x1, 7x7, b4)");
  cmd->add_option("--paths", *paths, "Paths to measure: reference, cpu-device, gpu (default cpu-device)")
      ->check(CLI::IsMember({"reference", "cpu-device", "gpu"}));
  cmd->add_option("--batch", *batches, "Batch sizes (default 4 1)")->check(CLI::Range(1, 64));
  auto pass_only = std::make_shared<std::string>();
  cmd->add_option("--pass", *pass_only, "Only passes whose name contains this text (forward, grad-input, grad-weight)");
  auto against = std::make_shared<std::string>();
  cmd->add_option("--against", *against,
                  "Also time each pass with this environment switch (NAME: set to 1; or NAME=VALUE) set, the two "
                  "alternating run by run; prints median CPU times, shares of the peak and the speed-up");
  cmd->callback([=] {
    gpu::Device& dev = gpu::Device::global();
    std::printf("device: %s (%s)\n", dev.profile().name.c_str(), dev.profile().driver.c_str());
    const FmaPeak peak = measure_fma_peak(dev);
    std::printf("FMA peak (best fma_peak shape: %s)  %8.1f GFLOP/s", peak.variant.c_str(), peak.gflops);
    if (dev.profile().is_cpu) {
      std::printf("  (%.1f GFLOP per CPU-second)\n", peak.gflops_per_cpu_second);
      std::printf("cpu%%: work per CPU-second as a share of the FMA loop's: steadier when other jobs share the cores\n");
    } else {
      std::printf("\n");
    }
    nlohmann::json results = nlohmann::json::array();
    run_conv_benchmarks(dev, peak, *paths, *batches, *only, *repeats, results, *against, *pass_only);
    if (!dev.stream().timings().empty()) {  // HEATNET_PROFILE=1: device time by kernel, all runs
      std::printf("\ndevice time by kernel (HEATNET_PROFILE, every run above):\n");
      for (const auto& [name, t] : dev.stream().timings())
        std::printf("  %10.1f ms  x%-6lld %s\n", t.total_ms, static_cast<long long>(t.count), name.c_str());
    }
    if (!json_path->empty()) {
      nlohmann::json j = {{"device", dev.profile().name}, {"driver", dev.profile().driver},
                          {"fma_peak_gflops", peak.gflops}, {"fma_peak_variant", peak.variant},
                          {"fma_peak_gflops_per_cpu_second", peak.gflops_per_cpu_second}, {"results", results}};
      io::write_atomic(*json_path, j.dump(2) + "\n");
    }
  });
}

}  // namespace heatnet::cli
