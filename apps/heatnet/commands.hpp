#pragma once
// Each subcommand lives in its own file and adds itself to the CLI here.
#include <CLI/CLI.hpp>

namespace heatnet::cli {

void add_devices_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_synth_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_infer_command(CLI::App& app);
void add_calibrate_command(CLI::App& app);
void add_align_command(CLI::App& app);
void add_calib_experiment_command(CLI::App& app);
void add_synth_board_command(CLI::App& app);
void add_calibrate_target_command(CLI::App& app);
void add_calib_compare_command(CLI::App& app);
void add_train_command(CLI::App& app);
void add_pseudo_label_command(CLI::App& app);
void add_demo_command(CLI::App& app);

}  // namespace heatnet::cli
