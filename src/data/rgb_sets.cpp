#include "heatnet/data/rgb_sets.hpp"

#include <algorithm>

#include "heatnet/data/classes.hpp"
#include "heatnet/error.hpp"

namespace heatnet::data {

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> images_in(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir.string() + ": missing folder");
  std::vector<fs::path> v;
  for (const auto& e : fs::directory_iterator(dir)) {
    auto ext = e.path().extension().string();
    if (ext == ".jpg" || ext == ".jpeg" || ext == ".png") v.push_back(e.path());
  }
  std::sort(v.begin(), v.end());
  if (v.empty()) throw InputError(dir.string() + ": no images");
  return v;
}

RgbFrame load_mapped(const RgbSample& s, bool vistas) {
  RgbFrame f;
  f.rgb = io::read_image(s.image, {3, 8});
  auto lab = io::read_label_png(s.label, {1, 8, f.rgb.width, f.rgb.height});
  f.label.resize(lab.u8.size());
  for (size_t i = 0; i < lab.u8.size(); ++i) {
    int v = lab.u8[i];
    if (vistas ? v >= kVistasClasses : (v > 18 && v != 255))
      throw InputError(s.label.string() + ": label id " + std::to_string(v) + (vistas ? " is not a Vistas v1.2 id (0..65)" : " is not a BDD train id (0..18, 255)"));
    f.label[i] = vistas ? vistas_to_fr13(v) : bdd_to_fr13(v);
  }
  return f;
}

}  // namespace

std::vector<RgbSample> list_vistas(const fs::path& root, const std::string& split) {
  fs::path labels = root / split / "v1.2" / "labels";
  if (!fs::is_directory(labels)) labels = root / split / "labels";
  std::vector<RgbSample> out;
  for (const auto& img : images_in(root / split / "images")) {
    fs::path label = labels / (img.stem().string() + ".png");
    if (!fs::exists(label)) throw InputError(label.string() + ": missing (labels for " + img.string() + ")");
    out.push_back({img, label});
  }
  return out;
}

RgbFrame load_vistas(const RgbSample& s) { return load_mapped(s, true); }

std::vector<RgbSample> list_bdd(const fs::path& root, const std::string& split) {
  bool legacy = !fs::is_directory(root / "images" / "10k") && fs::is_directory(root / "seg");
  fs::path images = legacy ? root / "seg" / "images" / split : root / "images" / "10k" / split;
  fs::path masks = legacy ? root / "seg" / "labels" / split : root / "labels" / "sem_seg" / "masks" / split;
  std::vector<RgbSample> out;
  for (const auto& img : images_in(images)) {
    fs::path label = masks / (img.stem().string() + (legacy ? "_train_id.png" : ".png"));
    if (!fs::exists(label)) throw InputError(label.string() + ": missing (mask for " + img.string() + ")");
    out.push_back({img, label});
  }
  return out;
}

RgbFrame load_bdd(const RgbSample& s) { return load_mapped(s, false); }

}  // namespace heatnet::data
