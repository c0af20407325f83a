// FMA peak and copy bandwidth for the bench commands (bench_peaks.hpp).
#include "bench_peaks.hpp"

#include <algorithm>
#include <cstdint>
#include <string>

#include "bench_timing.hpp"
#include "heatnet/gpu/kernel.hpp"
#include "heatnet/gpu/stream.hpp"
#include "heatnet/tensor/tensor.hpp"

namespace heatnet::cli {
namespace {

struct FmaPush {
  uint32_t iters;
  float m, c;
};

}  // namespace

// Several shapes, because the fastest differs by driver: on llvmpipe a dynamic loop with
// many accumulators spills and pays loop bookkeeping, while the fully unrolled shape with
// 2 to 4 accumulators runs several times faster. Reporting the best keeps the peak honest.
FmaPeak measure_fma_peak(gpu::Device& dev) {
  struct Variant {
    const char* kernel;
    int nacc;
    bool flat;
  };
  const Variant variants[] = {{"conv2d/fma_peak_loop2", 2, false}, {"conv2d/fma_peak_loop4", 4, false},
                              {"conv2d/fma_peak_loop8", 8, false}, {"conv2d/fma_peak_flat2", 2, true},
                              {"conv2d/fma_peak_flat4", 4, true}};
  const uint32_t groups = 1024, iters = 256, flat_iters = 32, invocations = groups * 64;
  Tensor out(dev, {int64_t(invocations) * 4});
  FmaPeak best;
  for (const Variant& v : variants) {
    gpu::Kernel& k = dev.kernels().get(v.kernel);
    // Flat variants do flat_iters iterations per dispatch: repeat to a comparable amount.
    const int dispatches = v.flat ? int(iters / flat_iters) : 1;
    Timing t = best_seconds(3, [&] {
      for (int d = 0; d < dispatches; ++d)
        dev.stream().dispatch(k, {out.span()}, FmaPush{iters, 0.9999f, 1e-4f}, {groups, 1, 1});
      dev.stream().sync();
    });
    const double flops = double(invocations) * (v.flat ? flat_iters * dispatches : iters) * 8 * v.nacc * 4 * 2;
    const double gf = flops / t.wall / 1e9;
    if (gf > best.gflops) best = {gf, flops / t.cpu / 1e9, std::string(v.kernel).substr(7)};
  }
  return best;
}

CopyBandwidth measure_copy_bandwidth(gpu::Device& dev, int mib) {
  gpu::Stream& stream = dev.stream();
  const uint64_t bytes = uint64_t(mib) << 20;
  Tensor a = Tensor::zeros({int64_t(bytes / 4)}, DType::I32), b = Tensor::zeros({int64_t(bytes / 4)}, DType::I32);
  stream.sync();
  const gpu::DeviceProfile& p = dev.profile();
  // The best of a storage-buffer copy and one reading through a texel view (where the device
  // allows one of the chunk), as kernels may read either way.
  uint64_t chunk = std::min<uint64_t>(p.max_storage_range, 64ull << 20) / 16 * 16;
  const bool texel = chunk / 16 <= p.max_texel_elements && (p.texel_offset_alignment <= 16 || chunk % p.texel_offset_alignment == 0);
  CopyBandwidth best;
  for (const char* name : {"runtime/copy_words", "runtime/copy_words_texel"}) {
    const bool tx = std::string(name).ends_with("texel");
    if (tx && !texel) continue;
    gpu::Kernel& copy = dev.kernels().get(name);
    Timing t = best_seconds(3, [&] {
      for (uint64_t off = 0; off < bytes; off += chunk) {
        const uint64_t n = std::min(chunk, bytes - off);
        const auto count = static_cast<uint32_t>(n / 16);
        const gpu::Arg src = tx ? gpu::texel(a.span().sub(off, n), VK_FORMAT_R32G32B32A32_UINT) : gpu::Arg(a.span().sub(off, n));
        stream.dispatch(copy, {src, b.span().sub(off, n)}, count, stream.groups_for(copy, count));
      }
      stream.sync();
    });
    const double gbs = 2.0 * double(bytes) / t.wall / 1e9, cpu = 2.0 * double(bytes) / t.cpu / 1e9;
    if (cpu > best.gbs_per_cpu_second) best.variant = tx ? "texel" : "storage";
    if (!tx) best.storage_gbs = gbs, best.storage_gbs_per_cpu_second = cpu;
    best.gbs = std::max(best.gbs, gbs), best.gbs_per_cpu_second = std::max(best.gbs_per_cpu_second, cpu);
  }
  return best;
}

}  // namespace heatnet::cli
