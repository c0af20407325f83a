#pragma once
// The device's own peaks, measured in the same run as the kernels they are compared with:
// FMA throughput (the best of several FMA-loop shapes, shaders/conv2d/fma_peak.comp) and
// the bandwidth of a plain vec4 shader copy (runtime/copy_words).
#include <string>

#include "heatnet/gpu/device.hpp"

namespace heatnet::cli {

struct FmaPeak {
  double gflops = 0, gflops_per_cpu_second = 0;  // best variant, wall and per CPU-second
  std::string variant;
};
FmaPeak measure_fma_peak(gpu::Device& dev);

// Bytes read plus bytes written per second (a copy of B bytes moves 2B), so memory-bound
// kernels can be compared with it by the bytes they read and write: the best of a
// storage-buffer copy and a copy reading through a storage texel view.
struct CopyBandwidth {
  double gbs = 0, gbs_per_cpu_second = 0;  // best, wall and per CPU-second
  std::string variant;                     // "storage" or "texel": the best per CPU-second
  double storage_gbs = 0, storage_gbs_per_cpu_second = 0;  // the storage-buffer copy alone
};
CopyBandwidth measure_copy_bandwidth(gpu::Device& dev, int mib);

}  // namespace heatnet::cli
