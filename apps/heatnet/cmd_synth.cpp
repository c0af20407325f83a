// heatnet synth: render the synthetic RGB-thermal driving world in the real data-set layouts.
#include <cstdio>

#include "commands.hpp"
#include "heatnet/error.hpp"
#include "heatnet/synth/synth.hpp"

namespace heatnet::cli {

void add_synth_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("synth", "Render the synthetic RGB-thermal world in the real data-set layouts");
  cmd->footer(
      "Day and night drives with ground truth and the rig's true calibration, deterministic per seed.\n"
      "Writes under DIR: freiburg/train/seq_XX_{day|night}/NN/{fl_rgb,fr_rgb,fl_ir,fl_ir_aligned,fl_depth},\n"
      "freiburg_gt/train/.../fl_rgb_labels (13-class ground truth, never for training),\n"
      "freiburg/test/{day|night}/{ImagesRGB,ImagesIR,SegmentationClass}, vistas/{training,validation}/\n"
      "{images,v1.2/labels}, mf/{images,labels,*.txt}, calibration.json, camchain.yaml, synth.json.\n"
      "Presets: tiny (unit tests: 240x81 RGB, 80x64 thermal, 3+3 train frames; the tiny demo renders 12 a drive), small (demo: 480x163 RGB,\n"
      "160x128 thermal, 160+160 train frames), full (authors' sizes: 1920x650 RGB, 640x512 thermal,\n200+200 train frames, about 4 GB).");
  auto out = std::make_shared<std::string>();
  auto preset = std::make_shared<std::string>("small");
  auto seed = std::make_shared<uint64_t>(1);
  auto threads = std::make_shared<int>(0);
  cmd->add_option("--out", *out, "Output folder (created; an earlier synth output there is replaced)")->required()->type_name("DIR");
  cmd->add_option("--preset", *preset, "tiny | small | full (default small)")
      ->check(CLI::IsMember({"tiny", "small", "full"}));
  cmd->add_option("--seed", *seed, "World seed (default 1); same seed and preset -> identical files");
  cmd->add_option("--threads", *threads, "Worker threads (default: all hardware threads)")->check(CLI::NonNegativeNumber);
  cmd->callback([=] {
    synth::SynthOptions o;
    o.out = *out;
    o.preset = *preset;
    o.seed = *seed;
    o.threads = *threads;
    auto s = synth::run_synth(o);
    std::printf("synth %s seed %llu: train %d day + %d night, test %d day + %d night, vistas %d, mf %d in %.1f s -> %s\n",
                preset->c_str(), (unsigned long long)*seed, s.train_day, s.train_night, s.test_day, s.test_night, s.vistas,
                s.mf, s.seconds, out->c_str());
  });
}

}  // namespace heatnet::cli
