// heatnet train: one stage of the HeatNet method from a JSON config, in a run folder.
#include <cstdio>

#include "commands.hpp"
#include "heatnet/train/config.hpp"
#include "heatnet/train/trainer.hpp"

namespace heatnet::cli {

void add_train_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("train", "Train one stage of HeatNet from a config file");
  cmd->footer(
      "The config (JSON) sets the model (preset + overrides), optimiser and schedule, data, loss terms\n"
      "(day CE, night teacher, adversarial) and run length; every key has the authors' value as default\n"
      "(see configs/). The run folder gets config.json, checkpoints/{latest,best,state}.safetensors,\n"
      "metrics.csv, eval.csv, curves.png and samples/{day,night}.png.");
  auto config = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto resume = std::make_shared<bool>(false);
  auto quiet = std::make_shared<bool>(false);
  cmd->add_option("--config", *config, "Training config (JSON)")->required()->type_name("FILE");
  cmd->add_option("--out", *out, "Run folder (default: runs/<config name>)")->type_name("DIR");
  cmd->add_flag("--resume", *resume, "Continue the run in --out from its latest checkpoint");
  cmd->add_flag("--quiet", *quiet, "No progress bar");
  cmd->callback([=] {
    train::TrainConfig c = train::load_config(*config);
    train::RunOptions o;
    o.out = out->empty() ? std::filesystem::path("runs") / c.name : std::filesystem::path(*out);
    o.resume = *resume;
    o.progress = !*quiet;
    auto r = train::run_training(c, o);
    std::printf("%s: %lld iterations in %.0f s, loss %.4f -> %.4f; best mIoU day %.1f night %.1f combined %.1f -> %s\n", c.name.c_str(),
                (long long)r.iterations, r.seconds, r.first_loss, r.last_loss, 100 * r.best.day.miou, 100 * r.best.night.miou,
                100 * r.best.combined.miou, r.best_checkpoint.string().c_str());
  });
}

}  // namespace heatnet::cli
