#pragma once
// Scoring a folder of predicted label maps against a folder of ground truth, so that any
// method's outputs are scored by the same protocol (`heatnet eval --predictions --labels`).
#include <filesystem>
#include <string>

#include "heatnet/eval/report.hpp"

namespace heatnet::eval {

// Which split an image belongs to. Auto: night if a folder of its path (relative to the
// labels root) contains "night" (the authors decide by path), or, for MF, if its name ends in
// N; day otherwise.
enum class Condition { Auto, Day, Night };

struct FolderScore {
  ConfusionMatrix day, night;
  int day_images = 0, night_images = 0;
  // Day, night and combined scores; a split without images is NaN throughout.
  ModelRow row(const std::string& model, const Protocol& p) const;
};

// Ground truth: every .png (8-bit ids) or .npy (integer ids) file under `labels`; if the tree
// has SegmentationClass folders (the Freiburg test layout), only the files inside them. Each
// label is matched to the prediction (.png 8-bit or .npy, 13-class ids) under `predictions`
// with the same name, ignoring a trailing _rgb, _ir, _label, _labels, _gt, _pred or _mask
// (several with one name: the one whose path agrees on day/night). InputError naming the file
// for a label without a prediction, sizes that differ, ids outside the protocol's range, an
// empty labels folder.
FolderScore score_prediction_folders(const std::filesystem::path& predictions, const std::filesystem::path& labels,
                                     const Protocol& p, Condition condition = Condition::Auto);

}  // namespace heatnet::eval
