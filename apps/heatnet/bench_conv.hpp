#pragma once
#include <CLI/CLI.hpp>

namespace heatnet::cli {
void add_bench_conv(CLI::App& bench);
}
