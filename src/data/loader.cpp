#include "heatnet/data/loader.hpp"

#include <algorithm>
#include <numeric>

#include "heatnet/error.hpp"

namespace heatnet::data {

namespace {
uint64_t mix(uint64_t a, uint64_t b) {
  uint64_t z = a * 0x9E3779B97F4A7C15ull + b + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Fisher-Yates with our own generator (std::shuffle's output is not portable).
std::vector<size_t> permutation(size_t n, uint64_t seed) {
  std::vector<size_t> p(n);
  std::iota(p.begin(), p.end(), 0);
  for (size_t i = n; i > 1; --i) std::swap(p[i - 1], p[mix(seed, i) % i]);
  return p;
}

void append(std::vector<float>& dst, const std::vector<float>& src) { dst.insert(dst.end(), src.begin(), src.end()); }
}  // namespace

PairLoader::PairLoader(std::vector<FreiburgSample> day, std::vector<FreiburgSample> night, LoaderConfig config)
    : day_(std::move(day)), night_(std::move(night)), config_(config) {
  if (config_.batch < 1) throw UsageError("batch size must be at least 1");
  if (day_.size() < size_t(config_.batch)) throw InputError("fewer day frames (" + std::to_string(day_.size()) + ") than one batch");
  if (night_.empty()) throw InputError("no night frames to pair the day frames with");
  for (const auto& s : day_)
    if (s.label.empty()) throw InputError(s.rgb.string() + ": day frame without labels");
  for (int t = 0; t < std::max(1, config_.threads); ++t) workers_.emplace_back([this] { work(); });
}

PairLoader::~PairLoader() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  for (auto& w : workers_) w.join();
}

Batch PairLoader::make(uint64_t index) const {
  const size_t per_epoch = batches_per_epoch();
  const uint64_t epoch = index / per_epoch, within = index % per_epoch;
  auto order = permutation(day_.size(), mix(config_.seed, epoch));
  Batch b;
  b.size = config_.batch;
  for (int j = 0; j < config_.batch; ++j) {
    uint64_t slot = mix(mix(config_.seed, index), uint64_t(j));
    const auto& d = day_[order[within * size_t(config_.batch) + size_t(j)]];
    const auto& n = night_[mix(slot, 1) % night_.size()];
    // One augmentation draw for both: the authors crop day and night with the same window.
    Augment a = draw_augment(config_.preprocess, slot);
    Prepared pd = prepare_train(load_freiburg(d), config_.preprocess, a);
    Prepared pn = prepare_train(load_freiburg(n), config_.preprocess, a);
    b.height = pd.height;
    b.width = pd.width;
    append(b.day_rgb, pd.rgb);
    append(b.day_thermal, pd.thermal);
    b.day_label.insert(b.day_label.end(), pd.label.begin(), pd.label.end());
    append(b.night_rgb, pn.rgb);
    append(b.night_thermal, pn.thermal);
  }
  return b;
}

void PairLoader::work() {
  for (;;) {
    uint64_t index;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [&] { return stop_ || claimed_ < consumed_ + uint64_t(std::max(1, config_.prefetch)); });
      if (stop_) return;
      index = claimed_++;
    }
    Batch b;
    std::exception_ptr err;
    try {
      b = make(index);
    } catch (...) {
      err = std::current_exception();
    }
    {
      std::lock_guard lock(mutex_);
      if (err && !error_) error_ = err;
      ready_[index] = std::move(b);
    }
    cv_.notify_all();
  }
}

Batch PairLoader::next() {
  std::unique_lock lock(mutex_);
  cv_.wait(lock, [&] { return error_ || ready_.count(consumed_); });
  if (error_) std::rethrow_exception(error_);
  Batch b = std::move(ready_[consumed_]);
  ready_.erase(consumed_++);
  lock.unlock();
  cv_.notify_all();
  return b;
}

}  // namespace heatnet::data
