#pragma once
// A threaded loader for HeatNet training: each batch slot is a labelled day RGB-T frame plus a
// random night RGB-T frame (domain adaptation), decoded and augmented ahead of the consumer.
// Batch b depends only on (seed, b): identical whatever the thread count or timing.
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "heatnet/data/freiburg.hpp"
#include "heatnet/data/preprocess.hpp"

namespace heatnet::data {

struct Batch {
  int size = 0, height = 0, width = 0;
  std::vector<float> day_rgb, day_thermal;      // N x 3 x H x W, N x 1 x H x W
  std::vector<uint8_t> day_label;               // N x H x W
  std::vector<float> night_rgb, night_thermal;  // night frames carry no labels
};

struct LoaderConfig {
  int batch = 8;
  uint64_t seed = 1;
  int threads = 2;
  int prefetch = 4;  // batches decoded ahead
  PreprocessConfig preprocess;
};

class PairLoader {
 public:
  // Day samples must have labels (InputError naming the first that has none).
  PairLoader(std::vector<FreiburgSample> day, std::vector<FreiburgSample> night, LoaderConfig config);
  ~PairLoader();
  PairLoader(const PairLoader&) = delete;
  PairLoader& operator=(const PairLoader&) = delete;

  // The next batch in order; rethrows a worker's error (e.g. an unreadable file).
  Batch next();
  // Day frames are drawn without replacement within an epoch of this many batches.
  size_t batches_per_epoch() const { return day_.size() / size_t(config_.batch); }

 private:
  Batch make(uint64_t index) const;
  void work();

  std::vector<FreiburgSample> day_, night_;
  LoaderConfig config_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<uint64_t, Batch> ready_;
  std::exception_ptr error_;
  uint64_t claimed_ = 0, consumed_ = 0;
  bool stop_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace heatnet::data
