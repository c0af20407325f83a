// heatnet: day and night semantic segmentation from RGB and thermal images, on Vulkan.
// Exit status: 0 success, 1 failure (device, numerics, I/O), 2 bad usage or bad input.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "commands.hpp"
#include "heatnet/error.hpp"
#include "heatnet/gpu/device.hpp"

static int run(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "heatnet: error: %s (see heatnet --help)\n", e.what());
    return 2;
  } catch (const heatnet::UsageError& e) {
    std::fprintf(stderr, "heatnet: error: %s\n", e.what());
    return 2;
  } catch (const heatnet::InputError& e) {
    std::fprintf(stderr, "heatnet: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "heatnet: error: %s\n", e.what());
    return 1;
  }
  return 0;
}

int main(int argc, char** argv) {
  CLI::App app{"heatnet: HeatNet (RGB-thermal day/night segmentation) on Vulkan compute.\n"
               "Environment: HEATNET_DEVICE=<index|name> picks the device, HEATNET_VALIDATE=1\n"
               "turns on the Vulkan validation layers, HEATNET_PROFILE=1 times every dispatch.",
               "heatnet"};
  app.set_version_flag("--version", std::string("heatnet ") + HEATNET_VERSION);
  app.require_subcommand(1);
  heatnet::cli::add_devices_command(app);
  heatnet::cli::add_bench_command(app);
  heatnet::cli::add_synth_command(app);
  heatnet::cli::add_eval_command(app);
  heatnet::cli::add_infer_command(app);
  heatnet::cli::add_calibrate_command(app);
  heatnet::cli::add_align_command(app);
  heatnet::cli::add_calib_experiment_command(app);
  heatnet::cli::add_synth_board_command(app);
  heatnet::cli::add_calibrate_target_command(app);
  heatnet::cli::add_calib_compare_command(app);
  heatnet::cli::add_train_command(app);
  heatnet::cli::add_pseudo_label_command(app);
  heatnet::cli::add_demo_command(app);
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    for (const auto* sub : app.get_subcommands([](const CLI::App*) { return true; }))
      known |= sub->get_name() == argv[1];
    if (!known) {
      std::fprintf(stderr, "heatnet: error: unknown command '%s' (see heatnet --help)\n", argv[1]);
      return 2;
    }
  }
  int status = run(app, argc, argv);
  if (status != 0) {
    // A failed command may leave minutes of recorded work on the device (a large network's
    // training step); draining it only to destroy the device delayed the error exit that long.
    // Outputs are written atomically, and every object of the command is gone by now.
    std::fflush(nullptr);
    std::_Exit(status);
  }
  heatnet::gpu::Device::release_global();
  return status;
}

