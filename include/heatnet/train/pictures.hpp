#pragma once
// Pictures of a run: loss and mIoU curves, and coloured predictions beside the input and the
// ground truth (class colours of REFERENCE.md).
#include <filesystem>
#include <string>
#include <vector>

#include "heatnet/data/preprocess.hpp"

namespace heatnet::train {

struct Curve {
  std::string name;
  std::vector<double> x, y;
};
// Two panels stacked: losses (log scale) and mIoU curves (0-100 %), each with a legend.
void write_curves_png(const std::filesystem::path& path, const std::vector<Curve>& losses, const std::vector<Curve>& miou);
// One row per frame: RGB | thermal | ground truth | prediction.
void write_samples_png(const std::filesystem::path& path, const std::vector<data::Prepared>& frames,
                       const std::vector<std::vector<int32_t>>& predicted);
// A 13-class id map as an RGB image (ignore 13 black).
void write_label_colours_png(const std::filesystem::path& path, const std::vector<int32_t>& ids, int width, int height);

}  // namespace heatnet::train
