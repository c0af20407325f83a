#pragma once
// Freiburg Thermal readers: the train layout (seq_XX_{day|night}/NN/fl_rgb, fl_ir_aligned,
// optional fl_rgb_labels) and the test layout ({day|night}/ImagesRGB, ImagesIR,
// SegmentationClass/*.npy). "Night" comes from the path, as in the authors' code.
#include <filesystem>
#include <string>
#include <vector>

#include "heatnet/io/image.hpp"

namespace heatnet::data {

struct FreiburgSample {
  std::filesystem::path rgb, thermal;  // 8-bit RGB; 16-bit thermal aligned to the RGB frame
  std::filesystem::path label;         // empty if none (night train frames have none)
  bool night = false;
  std::string sequence;                // "seq_00_day/00" or "day"
  std::string stamp;                   // "<secs>_<nsecs...>"
};

// Every fl_rgb frame under `train_root` (the folder holding seq_XX_*), sorted by sequence and
// stamp. `label_folder` names the per-drive label folder to pair ("fl_rgb_labels"); `label_root`
// (if not empty) is a parallel tree holding it instead (synth's freiburg_gt/train).
// InputError if the root is missing, has no sequences, or an RGB frame lacks its thermal.
std::vector<FreiburgSample> list_freiburg_train(const std::filesystem::path& train_root,
                                                const std::filesystem::path& label_root = {},
                                                const std::string& label_folder = "fl_rgb_labels");

// The test split of one condition ("day" or "night") under `test_root`; labels are required.
std::vector<FreiburgSample> list_freiburg_test(const std::filesystem::path& test_root, const std::string& condition);

struct RgbtFrame {
  io::Image rgb;               // 8-bit, 3 channels
  io::Image thermal;           // 16-bit, 1 channel, same size as rgb
  std::vector<uint8_t> label;  // 13-class ids 0..12 or 13 (ignore); empty if the sample has none
};

// Loads and checks one sample: bit depths, channels, equal RGB/thermal/label sizes and label ids
// in 0..13. Labels may be an 8-bit PNG or a .npy of integers (uint8, int32, int64).
RgbtFrame load_freiburg(const FreiburgSample& s);

// A 13-class label map from .png or .npy, checked to be width x height with ids in 0..13.
std::vector<uint8_t> load_fr13_label(const std::filesystem::path& path, int width, int height);

}  // namespace heatnet::data
