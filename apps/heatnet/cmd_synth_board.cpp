// heatnet synth-board: circle-board images of the synthetic rig for the target-based baseline.
#include <cstdio>

#include "commands.hpp"
#include "heatnet/synth/board.hpp"

namespace heatnet::cli {

void add_synth_board_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("synth-board", "Render a warm circle board in random poses for calibrate-target");
  cmd->footer(
      "The rig of `heatnet synth --preset P --seed S` (or of WORLD/calibration.json) sees an OpenCV asymmetric\n"
      "circle grid on a flat board in N poses (3 of 4 inside both RGB views and the thermal view, 1 of 4 near the\n"
      "thermal image's corners only). RGB: dark circles on a light board; thermal: warm (42 C) circles on a 20 C\n"
      "board, raw counts 22300 + 40 x C as fl_ir. Writes DIR/fl_rgb, fr_rgb, fl_ir (stems board_NNN), rig.json\n"
      "(the calibrators' RIG.json), calibration.json + camchain.yaml (the truth) and board.json (grid, poses).");
  auto o = std::make_shared<synth::BoardSetOptions>();
  auto grid = std::make_shared<std::string>("4x11");
  auto world = std::make_shared<std::string>();
  cmd->add_option("--out", o->out, "Output folder (an earlier synth-board output there is replaced)")->required()->type_name("DIR");
  cmd->add_option("--preset", o->preset, "Rig of this synth preset: tiny | small | full (default small)")
      ->check(CLI::IsMember({"tiny", "small", "full"}));
  cmd->add_option("--world", *world, "Use the rig of this heatnet synth output (its calibration.json)")->type_name("WORLD");
  cmd->add_option("--seed", o->seed, "Rig seed (as heatnet synth) and pose seed (default 1)");
  cmd->add_option("--boards,--board", o->boards, "Number of board poses (default 24)")->check(CLI::PositiveNumber);
  cmd->add_option("--grid", *grid, "Circles COLSxROWS (default 4x11)");
  cmd->add_option("--spacing", o->spec.spacing, "Grid spacing s in metres (circles 2 s apart in a row; default 0.1)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--supersample", o->supersample, "Samples per pixel side (default 4)")->check(CLI::Range(1, 16));
  cmd->add_option("--threads", o->threads, "Worker threads (default: all hardware threads)")->check(CLI::NonNegativeNumber);
  cmd->callback([=] {
    synth::parse_grid(*grid, o->spec.cols, o->spec.rows);
    o->world = *world;
    const synth::BoardSetStats s = synth::run_synth_board(*o);
    std::printf("synth-board: %d boards in both views + %d thermal-only, %dx%d grid, spacing %.3f m in %.1f s -> %s\n",
                s.both, s.thermal_only, o->spec.cols, o->spec.rows, s.spacing, s.seconds, o->out.string().c_str());
  });
}

}  // namespace heatnet::cli
