// heatnet bench kernels: one run measures the device's FMA peak and copy bandwidth, then
// every kernel family: the benchmark convolutions (GFLOP/s and share of the FMA peak) and
// the memory-bound ops (GB/s of the bytes they must read and write, and share of the copy
// bandwidth; the target is at least half). A kernel that also counts its FLOPs is rated
// against whichever bound takes longer on this device (roofline): its bytes at the copy
// bandwidth or its FLOPs at the FMA peak (GFLOP/s and share of the peak when compute-bound).
#include "bench_kernels.hpp"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bench_conv.hpp"
#include "bench_peaks.hpp"
#include "bench_timing.hpp"
#include "heatnet/gpu/device.hpp"
#include "heatnet/gpu/stream.hpp"
#include "heatnet/io/atomic_file.hpp"
#include "heatnet/ops/activation.hpp"
#include "heatnet/ops/batchnorm.hpp"
#include "heatnet/ops/elementwise.hpp"
#include "heatnet/ops/grid_sample.hpp"
#include "heatnet/ops/image_filters.hpp"
#include "heatnet/ops/loss.hpp"
#include "heatnet/ops/optim.hpp"
#include "heatnet/ops/pooling.hpp"
#include "heatnet/ops/reduce.hpp"
#include "heatnet/ops/resize.hpp"
#include "heatnet/ops/softmax.hpp"
#include "heatnet/tensor/tensor.hpp"

namespace heatnet::cli {
namespace {

struct MemKernel {
  std::string name;
  double bytes;  // the least the op must read plus write
  std::function<void()> run;
  double flops = 0;  // useful FLOPs (2 a multiply-add) where they may bound it, else 0
};

double mb(const Shape& s, double elem_bytes = 4) {
  double n = 1;
  for (int64_t d : s) n *= double(d);
  return n * elem_bytes;
}

// Sizes of a HeatNet training step at 256x512: 64-channel features at 1/4 scale, 9 classes.
std::vector<MemKernel> memory_kernels(gpu::Stream& stream) {
  const Shape feat{4, 64, 128, 128}, img{4, 3, 256, 512}, logit_s{4, 9, 256, 512};
  const double F = mb(feat), I = mb(img), L = mb(logit_s), P = mb({4, 256, 512});
  auto x = std::make_shared<Tensor>(Tensor::full(feat, 0.25f));
  auto dy = std::make_shared<Tensor>(Tensor::full(feat, 0.5f));
  auto ch = std::make_shared<Tensor>(Tensor::full({64}, 1.0f));
  auto zc = std::make_shared<Tensor>(Tensor::zeros({64}));
  auto image = std::make_shared<Tensor>(Tensor::full(img, 0.5f));
  auto logits = std::make_shared<Tensor>(Tensor::full(logit_s, 0.1f));
  auto labels = std::make_shared<Tensor>(Tensor::zeros({4, 256, 512}, DType::I32));
  // A near-identity warp (a few pixels of shift): what the day/night alignment samples.
  std::vector<float> g(size_t(4) * 256 * 512 * 2);
  for (size_t i = 0; i < g.size() / 2; ++i) {
    const size_t w = i % 512, h = (i / 512) % 256;
    g[2 * i] = (float(w) + 0.5f) / 256.0f - 1.0f + 0.01f;
    g[2 * i + 1] = (float(h) + 0.5f) / 128.0f - 1.0f - 0.01f;
  }
  auto grid = std::make_shared<Tensor>(Tensor::from({4, 256, 512, 2}, g));
  auto small = std::make_shared<Tensor>(Tensor::full({4, 64, 64, 64}, 0.5f));
  auto one = std::make_shared<Tensor>(Tensor::full({1}, 1.0f));
  ops::Pool2d pool;
  pool.kernel_h = pool.kernel_w = 3, pool.stride_h = pool.stride_w = 2, pool.pad_h = pool.pad_w = 1;
  auto pooled = std::make_shared<ops::MaxPoolResult>(ops::max_pool2d(*x, pool));
  auto bn = std::make_shared<ops::BatchNormResult>(ops::batch_norm_train(*x, *ch, *zc, *zc, *ch));
  const double Pq = F / 4;  // a pooled plane set
  auto params = std::make_shared<Tensor>(Tensor::full({4 << 20}, 0.1f));
  auto grads = std::make_shared<Tensor>(Tensor::full({4 << 20}, 0.01f));
  auto adam = std::make_shared<ops::AdamState>();
  auto sgd = std::make_shared<ops::SgdState>();
  const double W = double(4 << 20) * 4;
  auto s = [&stream](auto fn) { return [fn, &stream] { fn(); stream.sync(); }; };
  std::vector<MemKernel> k = {
      {"elementwise add", 3 * F, s([=] { (void)ops::add(*x, *dy); })},
      {"elementwise mul", 3 * F, s([=] { (void)ops::mul(*x, *dy); })},
      {"elementwise scale", 2 * F, s([=] { (void)ops::scale(*x, 0.5f); })},
      {"activation relu", 2 * F, s([=] { (void)ops::relu(*x); })},
      {"activation relu backward", 3 * F, s([=] { (void)ops::relu_backward(*dy, *x); })},
      {"activation leaky_relu", 2 * F, s([=] { (void)ops::leaky_relu(*x, 0.2f); })},
      {"activation prelu per-channel", 2 * F, s([=] { (void)ops::prelu(*x, *ch); })},
      {"batchnorm train forward", 2 * F, s([=] { (void)ops::batch_norm_train(*x, *ch, *zc, *zc, *ch); })},
      {"batchnorm backward", 3 * F,
       s([=] { (void)ops::batch_norm_backward(*dy, *x, *ch, bn->saved_mean, bn->saved_invstd); })},
      {"batchnorm eval", 2 * F, s([=] { (void)ops::batch_norm_eval(*x, *ch, *zc, *zc, *ch); })},
      {"pooling max 3x3/2", F + 2 * Pq, s([=] { (void)ops::max_pool2d(*x, pool); })},
      {"pooling max 3x3/2 backward", 2 * Pq + F,
       s([=] { (void)ops::max_pool2d_backward(pooled->output, pooled->indices, feat, pool); })},
      {"pooling adaptive avg 6x6", F, s([=] { (void)ops::adaptive_avg_pool2d(*x, 6, 6); })},
      {"resize bilinear x2", F / 4 + F, s([=] { (void)ops::resize_bilinear(*small, 128, 128); })},
      {"resize bilinear x2 backward", F + F / 4,
       s([=] { (void)ops::resize_bilinear_backward(*x, {4, 64, 64, 64}); })},
      {"softmax channels", 2 * L, s([=] { (void)ops::softmax(*logits); })},
      {"softmax log", 2 * L, s([=] { (void)ops::log_softmax(*logits); })},
      {"cross entropy", L + P, s([=] { (void)ops::cross_entropy(*logits, *labels); })},
      {"cross entropy backward", 2 * L + P, s([=] { (void)ops::cross_entropy_backward(*one, *logits, *labels); })},
      {"grid sample", I + 2 * P + I, s([=] { (void)ops::grid_sample(*image, *grid); })},
      {"grid sample backward input", I + 2 * P + I,
       s([=] { (void)ops::grid_sample_backward_input(*image, *grid, img); })},
      // reads grad_out, the input and the grid, writes the grid's gradient
      {"grid sample backward grid", 2 * I + 2 * P + 2 * P,
       s([=] { (void)ops::grid_sample_backward_grid(*image, *image, *grid); })},
      // A separable k-tap blur: k multiply-adds an output along x and k along y.
      {"filters gaussian blur 5x5", 2 * I, s([=] { (void)ops::gaussian_blur(*image, 5, 1.0); }), 2.0 * (5 + 5) * I / 4},
      {"filters gaussian blur 51 taps", 2 * I, s([=] { (void)ops::gaussian_blur(*image, 51, 8.0); }),
       2.0 * (51 + 51) * I / 4},
      {"filters sobel x", 2 * I, s([=] { (void)ops::sobel(*image, ops::Axis::X); })},
      {"filters central difference x", 2 * I, s([=] { (void)ops::central_difference(*image, ops::Axis::X); })},
      {"filters central difference y", 2 * I, s([=] { (void)ops::central_difference(*image, ops::Axis::Y); })},
      {"reduce sum", F, s([=] { (void)ops::sum(*x); })},
      {"reduce sum per channel", F, s([=] { (void)ops::sum_per_channel(*x); })},
      {"optim sgd momentum", 5 * W, s([=] { ops::sgd_step(*params, *grads, *sgd, {1e-3f, 0.9f, 0, 1e-4f, false}); })},
      {"optim adam", 7 * W, s([=] { ops::adam_step(*params, *grads, *adam, {}); })},
  };
  return k;
}

}  // namespace

void add_bench_kernels(CLI::App& bench) {
  auto* cmd = bench.add_subcommand("kernels", "Every kernel family beside the FMA peak and copy bandwidth of this device");
  auto json_path = std::make_shared<std::string>();
  auto only = std::make_shared<std::string>();
  auto repeats = std::make_shared<int>(3);
  cmd->add_option("--json", *json_path, "Also write the results to this JSON file");
  cmd->add_option("--only", *only, "Only kernels whose name contains this text (e.g. conv, 3x3, b1, softmax)");
  cmd->add_option("--repeats", *repeats, "Timed runs per figure (best is reported)")->check(CLI::Range(1, 100));
  cmd->callback([=] {
    gpu::Device& dev = gpu::Device::global();
    gpu::Stream& stream = dev.stream();
    const bool cpu = dev.profile().is_cpu;
    std::printf("device: %s (%s)\n", dev.profile().name.c_str(), dev.profile().driver.c_str());
    const FmaPeak peak = measure_fma_peak(dev);
    const CopyBandwidth copy = measure_copy_bandwidth(dev, 64);
    std::printf("FMA peak        %8.1f GFLOP/s (best fma_peak shape: %s)", peak.gflops, peak.variant.c_str());
    if (cpu) std::printf("  %.1f GFLOP per CPU-second", peak.gflops_per_cpu_second);
    std::printf("\ncopy bandwidth  %8.2f GB/s read+written (64 MiB shader copy, best: %s)", copy.gbs, copy.variant.c_str());
    if (cpu) std::printf("  %.2f GB per CPU-second", copy.gbs_per_cpu_second);
    std::printf("\n  storage-buffer copy %.2f GB/s", copy.storage_gbs);
    if (cpu) std::printf("  %.2f GB per CPU-second", copy.storage_gbs_per_cpu_second);
    std::printf("\n");
    nlohmann::json results = nlohmann::json::array();
    run_conv_benchmarks(dev, peak, {cpu ? "cpu-device" : "gpu"}, {4, 1}, *only, *repeats, results);

    std::printf("\nmemory-bound kernels (GB/s of the bytes each must read and write; target >= 50%% of copy)\n");
    std::printf("  compute-bound ones (their FLOPs at the FMA peak take longer than their bytes at the copy\n"
                "  bandwidth) are rated in GFLOP/s of their useful multiply-adds; target >= 50%% of the FMA peak\n");
    std::vector<std::string> slow;
    int measured = 0;
    // Rates of this run: per CPU-second on a software device (steadier on shared cores).
    const double bw = cpu ? copy.gbs_per_cpu_second : copy.gbs, fma = cpu ? peak.gflops_per_cpu_second : peak.gflops;
    for (const MemKernel& k : memory_kernels(stream)) {
      if (k.name.find(*only) == std::string::npos) continue;
      Timing t = best_seconds(*repeats, k.run);
      const double gbs = k.bytes / t.wall / 1e9, gbs_cpu = k.bytes / t.cpu / 1e9;
      const double frac = gbs / copy.gbs, frac_cpu = gbs_cpu / copy.gbs_per_cpu_second;
      const bool compute = k.flops > 0 && k.flops / fma >= k.bytes / bw;  // both in ns
      const double gf = k.flops / t.wall / 1e9, gf_cpu = k.flops / t.cpu / 1e9;
      const double pfrac = gf / peak.gflops, pfrac_cpu = gf_cpu / peak.gflops_per_cpu_second;
      const bool ok = compute ? (cpu ? pfrac_cpu : pfrac) >= 0.5 : (cpu ? frac_cpu : frac) >= 0.5;
      ++measured;
      if (!ok) slow.push_back(k.name);
      if (compute) {
        std::printf("  %-32s %8.2f ms %7.2f GFLOP/s %5.1f%% of peak", k.name.c_str(), t.wall * 1e3, gf, 100 * pfrac);
        if (cpu) std::printf("  cpu%% %6.1f", 100 * pfrac_cpu);
        std::printf("  %s (compute-bound: %.0f FLOP a byte)\n", ok ? "ok" : "BELOW HALF", k.flops / k.bytes);
      } else {
        std::printf("  %-32s %8.2f ms %7.2f GB/s %6.1f%% of copy", k.name.c_str(), t.wall * 1e3, gbs, 100 * frac);
        if (cpu) std::printf("  cpu%% %6.1f", 100 * frac_cpu);
        std::printf("  %s\n", ok ? "ok" : "BELOW HALF");
      }
      nlohmann::json r = {{"kernel", k.name}, {"ms", t.wall * 1e3}, {"bytes", k.bytes}, {"gbs", gbs},
                          {"fraction_of_copy", frac}, {"cpu_seconds", t.cpu},
                          {"fraction_of_copy_per_cpu_second", frac_cpu}, {"at_least_half", ok},
                          {"bound", compute ? "compute" : "memory"}};
      if (k.flops > 0) {
        r["flops"] = k.flops;
        r["gflops"] = gf;
        r["fraction_of_peak"] = pfrac;
        r["fraction_of_peak_per_cpu_second"] = pfrac_cpu;
      }
      results.push_back(r);
    }
    if (measured > 0) {
      std::printf("%d of %d kernels reach half their bound (copy bandwidth or FMA peak)%s", measured - int(slow.size()),
                  measured, cpu ? " (per CPU-second)" : "");
      if (!slow.empty()) {
        std::printf("; below:");
        for (const auto& n : slow) std::printf(" [%s]", n.c_str());
      }
      std::printf("\n");
    }
    if (!stream.timings().empty()) {  // HEATNET_PROFILE=1: device time by kernel over every run above
      std::vector<std::pair<double, std::string>> rows;
      for (const auto& [name, t] : stream.timings()) rows.push_back({t.total_ms, name + " x" + std::to_string(t.count)});
      std::sort(rows.rbegin(), rows.rend());
      std::printf("device time by kernel (HEATNET_PROFILE, every run):\n");
      for (size_t i = 0; i < rows.size() && i < 30; ++i) std::printf("  %8.1f ms  %s\n", rows[i].first, rows[i].second.c_str());
    }
    if (!json_path->empty()) {
      nlohmann::json j = {{"device", dev.profile().name}, {"driver", dev.profile().driver},
                          {"fma_peak_gflops", peak.gflops}, {"fma_peak_variant", peak.variant},
                          {"fma_peak_gflops_per_cpu_second", peak.gflops_per_cpu_second},
                          {"copy_gbs", copy.gbs}, {"copy_gbs_per_cpu_second", copy.gbs_per_cpu_second},
                          {"copy_variant", copy.variant}, {"rated_per_cpu_second", cpu}, {"storage_copy_gbs_per_cpu_second", copy.storage_gbs_per_cpu_second},
                          {"results", results}};
      io::write_atomic(*json_path, j.dump(2) + "\n");
    }
  });
}

}  // namespace heatnet::cli
