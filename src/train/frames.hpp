#pragma once
// The frames a run trains and evaluates on, and its batches: batch i depends only on
// (seed, i), so a resumed run sees exactly the batches an uninterrupted one would.
#include <cstdint>
#include <memory>
#include <vector>

#include "heatnet/data/freiburg.hpp"
#include "heatnet/data/loader.hpp"
#include "heatnet/data/preprocess.hpp"
#include "heatnet/train/config.hpp"

namespace heatnet::train {

data::PreprocessConfig preprocess_for(const DataSpec& d);
uint64_t mix_seed(uint64_t a, uint64_t b);

// Labelled day frames (Freiburg with pseudo-labels, or Vistas RGB with a blank thermal) and
// unlabelled night frames, decoded once when preloaded.
class TrainFrames {
 public:
  explicit TrainFrames(const TrainConfig& c);
  size_t day_count() const { return day_.size(); }
  size_t night_count() const { return night_.size(); }
  // Batch `index`: day frames without replacement within an epoch of `per_epoch` batches, night
  // frames drawn at random, one augmentation draw per day/night pair.
  data::Batch batch(uint64_t index, int batch_size, uint64_t seed, uint64_t per_epoch) const;

 private:
  data::RgbtFrame day_frame(size_t i) const;
  data::RgbtFrame night_frame(size_t i) const;
  DataSpec spec_;
  data::PreprocessConfig pre_;
  bool need_night_ = false;
  std::vector<data::FreiburgSample> day_, night_;
  std::vector<std::string> vistas_images_, vistas_labels_;
  std::vector<data::RgbtFrame> day_cache_, night_cache_;
};

// The Freiburg test split of one condition, prepared (fixed window, no randomness).
std::vector<data::Prepared> load_test_split(const DataSpec& d, const std::string& condition);

}  // namespace heatnet::train
