#include "frames.hpp"

#include "heatnet/data/rgb_sets.hpp"
#include "heatnet/error.hpp"

namespace heatnet::train {

uint64_t mix_seed(uint64_t a, uint64_t b) {
  uint64_t z = a * 0x9E3779B97F4A7C15ull + b + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

data::PreprocessConfig preprocess_for(const DataSpec& d) {
  data::PreprocessConfig p;
  p.flip_p = d.flip_p;
  p.rotate_p = d.rotate_p;
  p.max_rotation_deg = d.max_rotation_deg;
  p.brightness = d.brightness;
  p.contrast = d.contrast;
  p.saturation = d.saturation;
  return d.scale == 1 ? p : p.scaled(d.scale);
}

namespace {
// Evenly spread subset, so a capped set still covers every drive.
template <class T>
void spread(std::vector<T>& v, int n) {
  if (n <= 0 || v.size() <= size_t(n)) return;
  std::vector<T> out;
  for (int i = 0; i < n; ++i) out.push_back(v[size_t(i) * v.size() / size_t(n)]);
  v = std::move(out);
}
}  // namespace

TrainFrames::TrainFrames(const TrainConfig& c) : spec_(c.data), pre_(preprocess_for(c.data)) {
  if (spec_.source == "vistas") {
    for (const auto& s : data::list_vistas(spec_.train_root, "training")) {
      vistas_images_.push_back(s.image.string());
      vistas_labels_.push_back(s.label.string());
    }
    spread(vistas_images_, spec_.max_train_frames);
    spread(vistas_labels_, spec_.max_train_frames);
    day_.resize(vistas_images_.size());
  } else {
    for (auto& s : data::list_freiburg_train(spec_.train_root, spec_.label_root, spec_.label_folder))
      (s.night ? night_ : day_).push_back(std::move(s));
    std::erase_if(day_, [](const data::FreiburgSample& s) { return s.label.empty(); });
    if (day_.empty())
      throw InputError((spec_.label_root.empty() ? spec_.train_root : spec_.label_root).string() +
                       ": no day frame has a label in " + spec_.label_folder + " (data.label_root / data.label_folder)");
    spread(day_, spec_.max_train_frames);
    spread(night_, spec_.max_night_frames);
  }
  if (day_.size() < size_t(c.batch))
    throw InputError(spec_.train_root.string() + ": " + std::to_string(day_.size()) + " labelled frames, fewer than one batch of " +
                     std::to_string(c.batch));
  need_night_ = c.adversarial.enabled || !c.night_teacher.checkpoint.empty();
  if (need_night_ && night_.empty()) throw InputError(spec_.train_root.string() + ": no night frames (seq_XX_night)");
  if (spec_.preload) {
    // Filled into locals: day_frame() reads the cache once it is non-empty.
    std::vector<data::RgbtFrame> day, night;
    for (size_t i = 0; i < day_.size(); ++i) day.push_back(day_frame(i));
    if (need_night_)
      for (size_t i = 0; i < night_.size(); ++i) night.push_back(night_frame(i));
    day_cache_ = std::move(day);
    night_cache_ = std::move(night);
  }
}

data::RgbtFrame TrainFrames::day_frame(size_t i) const {
  if (!day_cache_.empty()) return day_cache_[i];
  if (spec_.source != "vistas") return data::load_freiburg(day_[i]);
  data::RgbFrame v = data::load_vistas({vistas_images_[i], vistas_labels_[i]});
  data::RgbtFrame f;
  f.rgb = std::move(v.rgb);
  f.thermal = io::Image::make(f.rgb.width, f.rgb.height, 1, 16);  // unused by an RGB network
  f.label = std::move(v.label);
  return f;
}

data::RgbtFrame TrainFrames::night_frame(size_t i) const {
  if (!night_cache_.empty()) return night_cache_[i];
  return data::load_freiburg(night_[i]);
}

data::Batch TrainFrames::batch(uint64_t index, int batch_size, uint64_t seed, uint64_t per_epoch) const {
  const uint64_t epoch = index / per_epoch, within = index % per_epoch;
  const size_t n = day_.size();
  std::vector<size_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = i;
  uint64_t pseed = mix_seed(seed, epoch);
  for (size_t i = n; i > 1; --i) std::swap(order[i - 1], order[mix_seed(pseed, i) % i]);
  data::Batch b;
  b.size = batch_size;
  for (int j = 0; j < batch_size; ++j) {
    uint64_t slot = mix_seed(mix_seed(seed, index), uint64_t(j));
    data::Augment a = data::draw_augment(pre_, slot);
    data::Prepared d = data::prepare_train(day_frame(order[(within * uint64_t(batch_size) + uint64_t(j)) % n]), pre_, a);
    b.height = d.height, b.width = d.width;
    b.day_rgb.insert(b.day_rgb.end(), d.rgb.begin(), d.rgb.end());
    b.day_thermal.insert(b.day_thermal.end(), d.thermal.begin(), d.thermal.end());
    b.day_label.insert(b.day_label.end(), d.label.begin(), d.label.end());
    if (need_night_) {
      data::Prepared nn = data::prepare_train(night_frame(mix_seed(slot, 1) % night_.size()), pre_, a);
      b.night_rgb.insert(b.night_rgb.end(), nn.rgb.begin(), nn.rgb.end());
      b.night_thermal.insert(b.night_thermal.end(), nn.thermal.begin(), nn.thermal.end());
    }
  }
  return b;
}

std::vector<data::Prepared> load_test_split(const DataSpec& d, const std::string& condition) {
  auto samples = data::list_freiburg_test(d.test_root, condition);
  spread(samples, d.max_test_frames);
  data::PreprocessConfig pre = preprocess_for(d);
  std::vector<data::Prepared> out;
  for (const auto& s : samples) out.push_back(data::prepare_test(data::load_freiburg(s), pre));
  return out;
}

}  // namespace heatnet::train
