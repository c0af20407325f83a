// heatnet pseudo-label: a trained RGB teacher labels the frames of a Freiburg train layout.
#include <cstdio>

#include "commands.hpp"
#include "heatnet/train/pseudo_label.hpp"

namespace heatnet::cli {

void add_pseudo_label_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("pseudo-label", "Label Freiburg train frames with a trained network (the RGB teacher)");
  cmd->footer(
      "Writes OUT/<seq>/<drive>/fl_rgb_labels/fl_rgb_labels_<stamp>.png (8-bit 13-class ids at the frame's\n"
      "size); a training config reads them with data.label_root = OUT. --confidence adds 16-bit PNGs of the\n"
      "max softmax probability (x 65535) in fl_rgb_labels_confidence.");
  auto o = std::make_shared<train::PseudoLabelOptions>();
  auto ckpt = std::make_shared<std::string>(), data = std::make_shared<std::string>(), out = std::make_shared<std::string>();
  auto quiet = std::make_shared<bool>(false);
  cmd->add_option("--checkpoint", *ckpt, "Checkpoint written by heatnet train")->required()->type_name("FILE");
  cmd->add_option("--data", *data, "Freiburg train root (holding seq_XX_{day|night})")->required()->type_name("DIR");
  cmd->add_option("--out", *out, "Label tree to write")->required()->type_name("DIR");
  cmd->add_option("--folder", o->folder, "Label folder name (default fl_rgb_labels)");
  cmd->add_option("--scale", o->scale, "Network input: the authors' 960x320 resize times this (default 1)")->check(CLI::PositiveNumber);
  cmd->add_option("--batch", o->batch, "Frames per forward (default 4)")->check(CLI::PositiveNumber);
  cmd->add_flag("--confidence", o->confidence, "Also write per-pixel confidence");
  cmd->add_flag("--night", o->night, "Label night frames too (the authors label day frames only)");
  cmd->add_flag("--quiet", *quiet, "No progress bar");
  cmd->callback([=] {
    o->checkpoint = *ckpt;
    o->train_root = *data;
    o->out = *out;
    o->progress = !*quiet;
    auto s = train::pseudo_label(*o);
    std::printf("pseudo-label: %d frames in %.1f s -> %s\n", s.frames, s.seconds, out->c_str());
  });
}

}  // namespace heatnet::cli
