#pragma once
// `heatnet pseudo-label`: a trained network (the RGB teacher M_D) labels the frames of a
// Freiburg train layout. Labels go to <out>/<seq>/<drive>/<folder>/<folder>_<stamp>.png (8-bit
// ids at the frame's own size), which `data.label_root` of a training config reads; with
// `confidence`, its max softmax probability as 16-bit PNGs (value * 65535) in <folder>_confidence.
#include <filesystem>
#include <string>

namespace heatnet::train {

struct PseudoLabelOptions {
  std::filesystem::path checkpoint;  // architecture from its metadata
  std::filesystem::path train_root;  // freiburg/train
  std::filesystem::path out;         // the label tree
  std::string folder = "fl_rgb_labels";
  bool confidence = false;
  bool night = false;                // label night frames too (the authors label day frames only)
  double scale = 1;                  // network input: the authors' 960x320 resize times this
  int batch = 4;
  bool progress = true;
};

struct PseudoLabelStats {
  int frames = 0;
  double seconds = 0;
};
PseudoLabelStats pseudo_label(const PseudoLabelOptions& options);

}  // namespace heatnet::train
