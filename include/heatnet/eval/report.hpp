#pragma once
// Day / night / combined scores in the Freiburg protocol and their Markdown and JSON reports.
#include <string>
#include <vector>

#include "heatnet/eval/confusion_matrix.hpp"
#include "heatnet/eval/protocol.hpp"

namespace heatnet::eval {

struct SplitScore {
  std::vector<double> iou;  // per matrix class, NaN where the union is empty
  double miou = 0;
};
SplitScore score(const ConfusionMatrix& m, const Protocol& p);

// Combined = per class (IoU_day + IoU_night) / 2, then the mean over scored classes; a class
// NaN in either split is NaN and skipped, as the authors' calculate_ious does.
SplitScore combine_day_night(const SplitScore& day, const SplitScore& night, const Protocol& p);

struct ModelRow {
  std::string model;
  SplitScore day, night, combined;
};

// A table like the paper's: one row per model, mIoU day / night / combined in percent,
// then per-class IoU for each split if `per_class`.
std::string markdown_table(const std::vector<ModelRow>& rows, const Protocol& p, bool per_class = false);
std::string json_report(const std::vector<ModelRow>& rows, const Protocol& p);

}  // namespace heatnet::eval
