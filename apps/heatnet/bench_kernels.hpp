#pragma once
#include <CLI/CLI.hpp>

namespace heatnet::cli {
void add_bench_kernels(CLI::App& bench);
}
