// heatnet demo: the whole HeatNet method and its ablation on the synthetic world.
#include <cstdio>

#include "commands.hpp"
#include "heatnet/train/demo.hpp"

namespace heatnet::cli {

void add_demo_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("demo", "Run the whole HeatNet method and the ablation on the synthetic world");
  cmd->footer(
      "Renders the synthetic world (heatnet synth), trains the RGB teacher, pseudo-labels, the thermal\n"
      "teacher, the ablation V2-V5, HeatNet (V6: stage 1 + stage 2) and the distilled RGB-only model, and\n"
      "prints day / night / combined mIoU. OUT gets data/, configs/ (one config per stage), runs/ (run\n"
      "folders with curves and sample pictures), labels/, table.md and table.json.");
  auto o = std::make_shared<train::DemoOptions>();
  auto out = std::make_shared<std::string>("heatnet-demo");
  auto quiet = std::make_shared<bool>(false), no_ablation = std::make_shared<bool>(false);
  cmd->add_option("--preset", o->preset, "tiny (a few minutes) | small (the demo, under 30 minutes here); default small")
      ->check(CLI::IsMember({"tiny", "small"}));
  cmd->add_option("--out", *out, "Output folder (default heatnet-demo)")->type_name("DIR");
  cmd->add_option("--seed", o->seed, "World and initialisation seed (default 1)");
  cmd->add_flag("--no-ablation", *no_ablation, "Skip V2-V5");
  cmd->add_flag("--quiet", *quiet, "No progress bars");
  cmd->callback([=] {
    o->out = *out;
    o->progress = !*quiet;
    o->ablation = !*no_ablation;
    auto r = train::run_demo(*o);
    std::printf("\nmIoU (%%) on the synthetic world, preset %s, seed %llu, %.0f s:\n\n%s\n", o->preset.c_str(),
                (unsigned long long)o->seed, r.seconds, r.table.c_str());
  });
}

}  // namespace heatnet::cli
