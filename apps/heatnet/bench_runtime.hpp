#pragma once
#include <CLI/CLI.hpp>

namespace heatnet::cli {
void add_bench_runtime(CLI::App& bench);
}
