// heatnet bench <what>: speed measurements, each beside the device's own peak from the same run.
#include "bench_conv.hpp"
#include "bench_kernels.hpp"
#include "bench_runtime.hpp"
#include "bench_train.hpp"
#include "commands.hpp"

namespace heatnet::cli {

void add_bench_command(CLI::App& app) {
  auto* bench = app.add_subcommand("bench", "Measure speed (each figure beside the device's peak from the same run)");
  bench->require_subcommand(1);
  add_bench_runtime(*bench);
  add_bench_conv(*bench);
  add_bench_kernels(*bench);
  add_bench_train(*bench);
}

}  // namespace heatnet::cli
