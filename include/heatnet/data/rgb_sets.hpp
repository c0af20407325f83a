#pragma once
// RGB-only labelled sets for the RGB teacher and for night evaluation: Mapillary Vistas v1.2
// and BDD100K semantic masks, each mapped to the 13 Freiburg classes on load.
#include <filesystem>
#include <string>
#include <vector>

#include "heatnet/io/image.hpp"

namespace heatnet::data {

struct RgbSample {
  std::filesystem::path image, label;
};

struct RgbFrame {
  io::Image rgb;               // 8-bit, 3 channels
  std::vector<uint8_t> label;  // 13-class ids (13 = ignore)
};

// Vistas: <root>/<split>/images/*.jpg with labels in <root>/<split>/v1.2/labels/*.png (the v2.0
// download) or <root>/<split>/labels/*.png (v1.2). split: "training" or "validation".
std::vector<RgbSample> list_vistas(const std::filesystem::path& root, const std::string& split);
// Labels are 8-bit (palettised or grey) Vistas ids 0..65; anything else is an InputError.
RgbFrame load_vistas(const RgbSample& s);

// BDD100K: the current layout <root>/images/10k/<split>/*.jpg + <root>/labels/sem_seg/masks/<split>/*.png,
// or the legacy <root>/seg/images/<split>/*.jpg + <root>/seg/labels/<split>/<name>_train_id.png.
// split: "train" or "val".
std::vector<RgbSample> list_bdd(const std::filesystem::path& root, const std::string& split);
// Masks hold Cityscapes train ids 0..18 or 255 (unknown -> ignore).
RgbFrame load_bdd(const RgbSample& s);

}  // namespace heatnet::data
