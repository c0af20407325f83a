// heatnet bench train: time per training step of a segmentation network on random data, its
// convolution work per step, and the device's FMA peak measured in the same run.
#include "bench_train.hpp"

#include <algorithm>
#include <cstdio>
#include <random>

#include <nlohmann/json.hpp>

#include "bench_peaks.hpp"
#include "bench_timing.hpp"
#include "heatnet/autograd/flop_counter.hpp"
#include "heatnet/autograd/loss_functions.hpp"
#include "heatnet/gpu/device.hpp"
#include "heatnet/gpu/stream.hpp"
#include "heatnet/io/atomic_file.hpp"
#include "heatnet/train/model_io.hpp"
#include "heatnet/train/optimizer.hpp"

namespace heatnet::cli {

namespace {

struct Case {
  std::string preset;
  int batch, height, width;
};

struct CaseResult {
  Timing best;
  double conv_gflop = 0;  // per step: forward, grad-input, grad-weight
  gpu::StreamStats per_step;  // of the last step
};

// One step is what the trainer does for a supervised stage: zero_grad, forward, cross
// entropy, backward, an RMSprop update, and the loss read back (the step's only sync).
CaseResult time_case(const Case& k, int steps, int warmup) {
  train::ModelSpec spec;
  spec.preset = k.preset;
  spec.modality = train::default_modality(k.preset);
  auto net = train::build_model(spec);
  net->train();
  train::OptimSpec os;
  train::Optimizer opt(os, *net);
  std::mt19937 rng(1);
  std::normal_distribution<float> nd;
  const int64_t n = k.batch, h = k.height, w = k.width;
  std::vector<float> rgb(size_t(n * 3 * h * w)), th(size_t(n * h * w));
  for (auto& v : rgb) v = nd(rng);
  for (auto& v : th) v = nd(rng);
  std::vector<int32_t> lab(size_t(n * h * w));
  for (size_t i = 0; i < lab.size(); ++i) lab[i] = int32_t((i / 7) % 13);
  autograd::Var r(Tensor::from<float>({n, 3, h, w}, rgb)), t(Tensor::from<float>({n, 1, h, w}, th));
  Tensor labels = Tensor::from<int32_t>({n, h, w}, lab);
  CaseResult res;
  gpu::Stream& stream = gpu::Device::global().stream();
  auto step = [&] {
    const gpu::StreamStats s0 = stream.stats();
    autograd::ConvFlopCounter flops;
    net->zero_grad();
    autograd::Var loss = autograd::cross_entropy(train::run_model(*net, spec.modality, r, t), labels);
    autograd::backward(loss);
    opt.step(1e-4);
    (void)loss.value().to_vector<float>();
    res.conv_gflop = flops.flops() / 1e9;
    const gpu::StreamStats& s1 = stream.stats();
    res.per_step = {s1.dispatches - s0.dispatches, s1.copies - s0.copies, s1.barriers - s0.barriers,
                    s1.submits - s0.submits, s1.syncs - s0.syncs};
  };
  for (int i = 0; i < warmup; ++i) step();  // builds the pipelines and the allocator's pools
  for (int i = 0; i < steps; ++i) {
    auto t0 = Clock::now();
    double c0 = cpu_seconds();
    step();
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count(), cpu = cpu_seconds() - c0;
    std::printf("  %s step %d: %.3f s wall, %.3f s CPU\n", k.preset.c_str(), i + 1, wall, cpu);
    std::fflush(stdout);
    res.best.wall = std::min(res.best.wall, wall);
    res.best.cpu = std::min(res.best.cpu, cpu);
  }
  return res;
}

// HEATNET_PROFILE=1: where the device time went, over every step run.
void print_kernel_times(const gpu::Stream& stream) {
  std::vector<std::pair<double, std::string>> rows;
  double total = 0;
  for (const auto& [name, t] : stream.timings()) {
    rows.push_back({t.total_ms, name + " x" + std::to_string(t.count)});
    total += t.total_ms;
  }
  std::sort(rows.rbegin(), rows.rend());
  std::printf("device time by kernel (HEATNET_PROFILE, all steps, %.0f ms):\n", total);
  for (size_t i = 0; i < rows.size() && i < 40; ++i)
    std::printf("  %8.1f ms %5.1f%%  %s\n", rows[i].first, 100 * rows[i].first / total, rows[i].second.c_str());
}

}  // namespace

void add_bench_train(CLI::App& bench) {
  auto* cmd = bench.add_subcommand("train", "Seconds per training step (forward, CE, backward, RMSprop) beside the FMA peak");
  cmd->footer("Default: heatnet-r50 at batch 8, 320x640 (the authors' setting), then the demo's network\n"
              "(heatnet-tiny at batch 2, 40x80). Prints each timed step, the best, the convolution work\n"
              "of a step (forward + grad-input + grad-weight) as GFLOP/s and its share of the FMA peak\n"
              "measured first in the same run. Compare with tools/bench_torch_train.py.");
  auto preset = std::make_shared<std::string>();
  auto batch = std::make_shared<int>(8), height = std::make_shared<int>(320), width = std::make_shared<int>(640);
  auto steps = std::make_shared<int>(2), warmup = std::make_shared<int>(1);
  auto skip_demo = std::make_shared<bool>(false);
  auto json_path = std::make_shared<std::string>();
  cmd->add_option("--preset", *preset, "Architecture (default heatnet-r50)");
  cmd->add_option("--batch", *batch, "Batch (default 8)")->check(CLI::PositiveNumber);
  cmd->add_option("--height", *height, "Input height (default 320)")->check(CLI::PositiveNumber);
  cmd->add_option("--width", *width, "Input width (default 640)")->check(CLI::PositiveNumber);
  cmd->add_option("--steps", *steps, "Timed steps (default 2; the best is reported)")->check(CLI::PositiveNumber);
  cmd->add_option("--warmup", *warmup, "Untimed steps first (default 1)")->check(CLI::NonNegativeNumber);
  cmd->add_flag("--no-demo", *skip_demo, "Skip the demo network");
  cmd->add_option("--json", *json_path, "Also write the results to this JSON file");
  cmd->callback([=] {
    gpu::Device& dev = gpu::Device::global();
    const bool cpu = dev.profile().is_cpu;
    std::printf("device: %s (%s)\n", dev.profile().name.c_str(), dev.profile().driver.c_str());
    const FmaPeak peak = measure_fma_peak(dev);
    std::printf("FMA peak %.1f GFLOP/s", peak.gflops);
    if (cpu) std::printf(", %.1f GFLOP per CPU-second", peak.gflops_per_cpu_second);
    std::printf("\n");
    std::vector<Case> cases{{preset->empty() ? "heatnet-r50" : *preset, *batch, *height, *width}};
    if (!*skip_demo) cases.push_back({"heatnet-tiny", 2, 40, 80});
    nlohmann::json results = nlohmann::json::array();
    for (const Case& k : cases) {
      const CaseResult r = time_case(k, *steps, *warmup);
      const double gfs = r.conv_gflop / r.best.wall, gfs_cpu = r.conv_gflop / r.best.cpu;
      std::printf("%-14s batch %d %dx%d: %.3f s/step wall, %.3f s CPU (best of %d after %d warm-up); "
                  "conv %.1f GFLOP/step = %.1f GFLOP/s, %.1f%% of peak",
                  k.preset.c_str(), k.batch, k.height, k.width, r.best.wall, r.best.cpu, *steps, *warmup, r.conv_gflop, gfs,
                  100 * gfs / peak.gflops);
      if (cpu) std::printf(" (%.1f%% per CPU-second)", 100 * gfs_cpu / peak.gflops_per_cpu_second);
      const gpu::StreamStats& s = r.per_step;
      std::printf("\n  per step: %llu dispatches, %llu copies, %llu barriers, %llu submits, %llu host waits\n",
                  (unsigned long long)s.dispatches, (unsigned long long)s.copies, (unsigned long long)s.barriers,
                  (unsigned long long)s.submits, (unsigned long long)s.syncs);
      std::fflush(stdout);
      results.push_back({{"preset", k.preset}, {"batch", k.batch}, {"height", k.height}, {"width", k.width},
                         {"seconds_wall", r.best.wall}, {"seconds_cpu", r.best.cpu}, {"conv_gflop", r.conv_gflop},
                         {"conv_gflops", gfs}, {"conv_gflops_per_cpu_second", gfs_cpu}});
    }
    if (dev.profiling_enabled()) print_kernel_times(dev.stream());
    if (!json_path->empty()) {
      nlohmann::json j = {{"device", dev.profile().name}, {"driver", dev.profile().driver},
                          {"fma_peak_gflops", peak.gflops}, {"fma_peak_gflops_per_cpu_second", peak.gflops_per_cpu_second},
                          {"steps", results}};
      io::write_atomic(*json_path, j.dump(2) + "\n");
    }
  });
}

}  // namespace heatnet::cli
