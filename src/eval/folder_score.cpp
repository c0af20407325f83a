#include "heatnet/eval/folder_score.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "heatnet/error.hpp"
#include "heatnet/io/image.hpp"
#include "heatnet/io/npy.hpp"

namespace fs = std::filesystem;

namespace heatnet::eval {
namespace {

struct IdMap {
  int width = 0, height = 0;
  std::vector<int64_t> ids;
};

IdMap read_ids(const fs::path& path) {
  IdMap m;
  if (path.extension() == ".npy") {
    io::NpyArray a = io::read_npy(path);
    bool hw = a.shape.size() == 2 || (a.shape.size() == 3 && a.shape[2] == 1);
    if (!hw) throw InputError(path.string() + ": expected an (H, W) array of class ids");
    m.height = int(a.shape[0]), m.width = int(a.shape[1]);
    m.ids = io::npy_as<int64_t>(a, path);
    return m;
  }
  io::Image im = io::read_label_png(path, {1, 8, 0, 0});
  m.width = im.width, m.height = im.height;
  m.ids.assign(im.u8.begin(), im.u8.end());
  return m;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

// The name a label and its prediction share.
std::string match_key(const fs::path& p) {
  std::string stem = p.stem().string();
  for (const char* suffix : {"_rgb", "_ir", "_labels", "_label", "_gt", "_pred", "_mask"}) {
    std::string s = suffix;
    if (stem.size() > s.size() && stem.compare(stem.size() - s.size(), s.size(), s) == 0)
      return stem.substr(0, stem.size() - s.size());
  }
  return stem;
}

bool path_says_night(const fs::path& relative) {
  for (const auto& part : relative.parent_path())
    if (lower(part.string()).find("night") != std::string::npos) return true;
  return false;
}

bool is_id_file(const fs::directory_entry& e) {
  if (!e.is_regular_file()) return false;
  auto ext = lower(e.path().extension().string());
  return ext == ".png" || ext == ".npy";
}

std::vector<fs::path> id_files(const fs::path& root, const char* what) {
  if (!fs::is_directory(root)) throw InputError(root.string() + ": " + what + " folder does not exist");
  std::vector<fs::path> all;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (is_id_file(e)) all.push_back(e.path());
  std::sort(all.begin(), all.end());
  return all;
}

}  // namespace

ModelRow FolderScore::row(const std::string& model, const Protocol& p) const {
  auto split = [&](const ConfusionMatrix& m, int images) {
    if (images > 0) return score(m, p);
    SplitScore s;
    s.iou.assign(size_t(p.classes), NAN);
    s.miou = NAN;
    return s;
  };
  ModelRow r;
  r.model = model;
  r.day = split(day, day_images);
  r.night = split(night, night_images);
  r.combined = combine_day_night(r.day, r.night, p);
  return r;
}

FolderScore score_prediction_folders(const fs::path& predictions, const fs::path& labels, const Protocol& p,
                                     Condition condition) {
  std::vector<fs::path> label_files = id_files(labels, "labels");
  bool segmentation_class = std::any_of(label_files.begin(), label_files.end(),
                                        [](const fs::path& f) { return f.parent_path().filename() == "SegmentationClass"; });
  if (segmentation_class)
    std::erase_if(label_files, [](const fs::path& f) { return f.parent_path().filename() != "SegmentationClass"; });
  if (label_files.empty()) throw InputError(labels.string() + ": no label files (.png or .npy)");

  std::multimap<std::string, fs::path> by_key;
  for (const auto& f : id_files(predictions, "predictions")) by_key.emplace(match_key(f), f);

  FolderScore out{ConfusionMatrix(p.classes), ConfusionMatrix(p.classes)};
  std::vector<int32_t> truth, pred;
  for (const auto& label_path : label_files) {
    fs::path rel = fs::relative(label_path, labels);
    bool night = condition == Condition::Night ||
                 (condition == Condition::Auto &&
                  (path_says_night(rel) || (p.night_from_mf_name && !match_key(rel).empty() && match_key(rel).back() == 'N')));
    // The prediction: the only one with this name, or the one agreeing on day/night.
    auto [lo, hi] = by_key.equal_range(match_key(label_path));
    std::vector<fs::path> found;
    for (auto it = lo; it != hi; ++it) found.push_back(it->second);
    if (found.size() > 1)
      std::erase_if(found, [&](const fs::path& f) { return path_says_night(fs::relative(f, predictions)) != night; });
    if (found.empty()) throw InputError(label_path.string() + ": no prediction named " + match_key(label_path) + " under " + predictions.string());
    if (found.size() > 1) throw InputError(label_path.string() + ": several predictions match (" + found[0].string() + ", " + found[1].string() + ")");

    IdMap t = read_ids(label_path), q = read_ids(found[0]);
    if (t.width != q.width || t.height != q.height)
      throw InputError(found[0].string() + ": prediction is " + std::to_string(q.width) + "x" + std::to_string(q.height) +
                       " but its label " + label_path.string() + " is " + std::to_string(t.width) + "x" + std::to_string(t.height));
    truth.resize(t.ids.size());
    pred.resize(t.ids.size());
    for (size_t i = 0; i < t.ids.size(); ++i) {
      int64_t g = t.ids[i], c = q.ids[i];
      if (g < 0 || g >= int64_t(p.label_map.size()))
        throw InputError(label_path.string() + ": label id " + std::to_string(g) + " is not a " + p.name + " id");
      if (c < 0 || c >= int64_t(p.prediction_map.size()))
        throw InputError(found[0].string() + ": predicted id " + std::to_string(c) + " outside 0.." + std::to_string(p.prediction_map.size() - 1));
      truth[i] = p.label_map[size_t(g)];  // -1: ignored by the matrix
      pred[i] = p.prediction_map[size_t(c)];
    }
    (night ? out.night : out.day).add(truth, pred);
    ++(night ? out.night_images : out.day_images);
  }
  return out;
}

}  // namespace heatnet::eval
