#pragma once
// Scores a network on prepared Freiburg test frames in the Freiburg protocol (one confusion
// matrix per split), in inference mode unless asked for the authors' training-mode evaluation.
#include <filesystem>
#include <string>
#include <vector>

#include "heatnet/data/preprocess.hpp"
#include "heatnet/eval/report.hpp"
#include "heatnet/nn/segmentation_net.hpp"

namespace heatnet::train {

// Per-pixel predictions (argmax) of each frame, H x W ids.
std::vector<std::vector<int32_t>> predict(nn::SegmentationNet& net, const std::string& modality,
                                          const std::vector<data::Prepared>& frames, bool training_mode = false,
                                          int batch = 4);
eval::ConfusionMatrix confusion(const std::vector<data::Prepared>& frames, const std::vector<std::vector<int32_t>>& predicted,
                                int classes = 13);

// Day, night and combined scores of `net` on the two splits.
eval::ModelRow evaluate_day_night(nn::SegmentationNet& net, const std::string& modality, const std::string& name,
                                  const std::vector<data::Prepared>& day, const std::vector<data::Prepared>& night,
                                  bool training_mode = false);

// A checkpoint scored on a Freiburg test layout (`test_root` holding day/ and night/), with
// the authors' test preprocessing at `scale` of their geometry. The architecture comes from
// the checkpoint's heatnet.model metadata, or, for files without it (the authors' weights
// converted with tools/convert_checkpoint.py), from `arch` and `modality` (rgb | thermal | rgbt).
eval::ModelRow evaluate_checkpoint(const std::filesystem::path& checkpoint, const std::filesystem::path& test_root,
                                   const std::string& name, double scale = 1, bool training_mode = false,
                                   const std::string& arch = {}, const std::string& modality = {});

}  // namespace heatnet::train
