#include "heatnet/data/freiburg.hpp"

#include <algorithm>

#include "heatnet/data/classes.hpp"
#include "heatnet/error.hpp"
#include "heatnet/io/npy.hpp"

namespace heatnet::data {

namespace fs = std::filesystem;

namespace {

void require_dir(const fs::path& p) {
  if (!fs::is_directory(p)) throw InputError(p.string() + ": missing folder");
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

std::vector<fs::path> sorted_entries(const fs::path& dir) {
  std::vector<fs::path> v;
  for (const auto& e : fs::directory_iterator(dir)) v.push_back(e.path());
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace

std::vector<FreiburgSample> list_freiburg_train(const fs::path& root, const fs::path& label_root, const std::string& label_folder) {
  require_dir(root);
  std::vector<FreiburgSample> out;
  int seqs = 0;
  for (const auto& seq : sorted_entries(root)) {
    std::string name = seq.filename().string();
    if (!fs::is_directory(seq) || !starts_with(name, "seq_")) continue;
    bool night = name.find("night") != std::string::npos;
    ++seqs;
    for (const auto& drive : sorted_entries(seq)) {
      if (!fs::is_directory(drive / "fl_rgb")) continue;
      std::string rel = name + "/" + drive.filename().string();
      for (const auto& rgb : sorted_entries(drive / "fl_rgb")) {
        std::string f = rgb.filename().string();
        if (rgb.extension() != ".png" || !starts_with(f, "fl_rgb_")) continue;
        FreiburgSample s;
        s.stamp = f.substr(7, f.size() - 11);
        s.rgb = rgb;
        s.thermal = drive / "fl_ir_aligned" / ("fl_ir_aligned_" + s.stamp + ".png");
        if (!fs::exists(s.thermal)) throw InputError(s.thermal.string() + ": missing (thermal frame for " + rgb.string() + ")");
        fs::path label_dir = label_root.empty() ? drive / label_folder : label_root / name / drive.filename() / label_folder;
        fs::path label = label_dir / (label_folder + "_" + s.stamp + ".png");
        if (fs::exists(label)) s.label = label;
        s.night = night;
        s.sequence = rel;
        out.push_back(std::move(s));
      }
    }
  }
  if (!seqs) throw InputError(root.string() + ": no seq_XX_day|night folders (not a Freiburg Thermal train folder)");
  return out;
}

std::vector<FreiburgSample> list_freiburg_test(const fs::path& root, const std::string& condition) {
  fs::path dir = root / condition;
  require_dir(dir / "ImagesRGB");
  require_dir(dir / "ImagesIR");
  require_dir(dir / "SegmentationClass");
  std::vector<FreiburgSample> out;
  for (const auto& rgb : sorted_entries(dir / "ImagesRGB")) {
    std::string f = rgb.filename().string();
    const std::string tail = "_rgb.png";
    if (f.size() <= tail.size() || f.compare(f.size() - tail.size(), tail.size(), tail) != 0) continue;
    std::string stem = f.substr(0, f.size() - tail.size());
    FreiburgSample s;
    s.rgb = rgb;
    s.thermal = dir / "ImagesIR" / (stem + "_ir.png");
    // The published test set's IR names drop the trailing 0 of the stamp.
    if (!fs::exists(s.thermal) && stem.size() > 1 && stem.back() == '0') {
      fs::path alt = dir / "ImagesIR" / (stem.substr(0, stem.size() - 1) + "_ir.png");
      if (fs::exists(alt)) s.thermal = alt;
    }
    s.label = dir / "SegmentationClass" / (stem + "_rgb.npy");
    if (!fs::exists(s.label)) s.label = dir / "SegmentationClass" / (stem + ".npy");
    if (!fs::exists(s.thermal)) throw InputError(s.thermal.string() + ": missing (thermal image for " + rgb.string() + ")");
    if (!fs::exists(s.label)) throw InputError(s.label.string() + ": missing (labels for " + rgb.string() + ")");
    s.night = condition == "night";
    s.sequence = condition;
    s.stamp = starts_with(stem, "fl_ir_aligned_") ? stem.substr(14) : stem;
    out.push_back(std::move(s));
  }
  if (out.empty()) throw InputError((dir / "ImagesRGB").string() + ": no *_rgb.png images");
  return out;
}

std::vector<uint8_t> load_fr13_label(const fs::path& path, int width, int height) {
  std::vector<uint8_t> label;
  if (path.extension() == ".npy") {
    auto a = io::read_npy(path);
    bool hw = a.shape.size() == 2 || (a.shape.size() == 3 && a.shape[2] == 1);
    if (!hw || a.shape[0] != height || a.shape[1] != width)
      throw InputError(path.string() + ": label array of the wrong shape (expected " + std::to_string(height) + "x" + std::to_string(width) + ")");
    auto v = io::npy_as<int64_t>(a, path);
    label.resize(v.size());
    for (size_t i = 0; i < v.size(); ++i) {
      if (v[i] < 0 || v[i] > kIgnore) throw InputError(path.string() + ": label id " + std::to_string(v[i]) + " out of range 0..13");
      label[i] = uint8_t(v[i]);
    }
    return label;
  }
  auto im = io::read_label_png(path, {1, 8, width, height});
  for (auto v : im.u8)
    if (v > kIgnore) throw InputError(path.string() + ": label id " + std::to_string(v) + " out of range 0..13");
  return std::move(im.u8);
}

RgbtFrame load_freiburg(const FreiburgSample& s) {
  RgbtFrame f;
  f.rgb = io::read_image(s.rgb, {3, 8});
  f.thermal = io::read_image(s.thermal, {1, 16});
  if (f.thermal.width != f.rgb.width || f.thermal.height != f.rgb.height)
    throw InputError(s.thermal.string() + ": size " + std::to_string(f.thermal.width) + "x" + std::to_string(f.thermal.height) +
                     " does not match its RGB image " + std::to_string(f.rgb.width) + "x" + std::to_string(f.rgb.height));
  if (!s.label.empty()) f.label = load_fr13_label(s.label, f.rgb.width, f.rgb.height);
  return f;
}

}  // namespace heatnet::data
