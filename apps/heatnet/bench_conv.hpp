#pragma once
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench_peaks.hpp"

namespace heatnet::cli {
void add_bench_conv(CLI::App& bench);

// The benchmark convolutions (the list: 3x3, dilated, stem, 1x1) at each batch size,
// forward / grad-input / grad-weight on each path, printed and appended to `results`, each
// beside `peak`. Shapes whose name does not contain `only` are skipped. A non-empty `against`
// names an environment switch: each pass is then timed with it set and unset, alternating.
// Passes whose name does not contain `pass_only` (forward, grad-input, grad-weight) are skipped.
void run_conv_benchmarks(gpu::Device& dev, const FmaPeak& peak, const std::vector<std::string>& paths,
                         const std::vector<int>& batches, const std::string& only, int repeats, nlohmann::json& results,
                         const std::string& against = "", const std::string& pass_only = "");
}  // namespace heatnet::cli
