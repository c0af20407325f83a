#pragma once
#include <CLI/CLI.hpp>

namespace heatnet::cli {
// heatnet bench train: seconds per training step (forward, cross entropy, backward, RMSprop).
void add_bench_train(CLI::App& bench);
}  // namespace heatnet::cli
