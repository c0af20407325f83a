#pragma once
// The authors' preprocessing and augmentations (REFERENCE.md): resize to 960x320, fixed column
// windows ([150, 850) for training, [148, 852) for testing), a random 320x640 crop shared by a
// day/night pair, horizontal flip p=0.5, rotation U(-20, 20) deg with p=0.5 (nearest for labels),
// colour jitter on RGB; thermal clipped to [21800, 25000] and both scaled to [-1, 1].
// Sizes scale with the synthetic presets through PreprocessConfig::scaled.
#include <cstdint>
#include <vector>

#include "heatnet/data/freiburg.hpp"

namespace heatnet::data {

inline constexpr double kThermalMin = 21800, kThermalMax = 25000;
// (clip(raw) - min) / (max - min), then (x - 0.5) / 0.5.
float normalise_thermal(double raw);
// v / 255, then (x - 0.5) / 0.5.
float normalise_rgb(double v);

struct Window {
  int x0 = 0, y0 = 0, width = 0, height = 0;
  bool operator==(const Window&) const = default;
};

struct PreprocessConfig {
  int resize_width = 960, resize_height = 320;
  Window train_columns{150, 0, 700, 320};
  Window test_columns{148, 0, 704, 320};
  int crop_width = 640, crop_height = 320;
  double flip_p = 0.5, rotate_p = 0.5, max_rotation_deg = 20;
  double brightness = 0.2, contrast = 0.2, saturation = 0.2;  // colour jitter: factors in [1-j, 1+j]
  // The same geometry for images `s` times the authors' size (rounded to whole pixels).
  PreprocessConfig scaled(double s) const;
};

// One draw of the random augmentation; the same draw is applied to both frames of a pair.
struct Augment {
  Window crop;  // inside the training window, in resized coordinates
  bool flip = false;
  double angle_deg = 0;
  double brightness = 1, contrast = 1, saturation = 1;
};
Augment draw_augment(const PreprocessConfig& c, uint64_t seed);

// Host tensors ready for the network: CHW floats, labels row-major (13 = ignore).
struct Prepared {
  int width = 0, height = 0;
  std::vector<float> rgb;      // 3 x H x W in [-1, 1]
  std::vector<float> thermal;  // 1 x H x W in [-1, 1]
  std::vector<uint8_t> label;  // H x W, empty if the frame had none
};

// Resize (bilinear images, nearest labels), then the fixed test window; no randomness.
Prepared prepare_test(const RgbtFrame& f, const PreprocessConfig& c);
// Resize, the fixed training window, then the augmentation (crop, flip, rotation, jitter).
// Pixels rotated in from outside become 0 in the images and 13 (ignore) in the labels.
Prepared prepare_train(const RgbtFrame& f, const PreprocessConfig& c, const Augment& a);

}  // namespace heatnet::data
