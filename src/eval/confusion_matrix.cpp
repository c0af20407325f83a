#include "heatnet/eval/confusion_matrix.hpp"

#include <cmath>
#include <string>

#include "heatnet/error.hpp"

namespace heatnet::eval {

ConfusionMatrix::ConfusionMatrix(int classes) : classes_(classes) {
  if (classes <= 0) throw Error("ConfusionMatrix needs at least one class");
  counts_.assign(static_cast<size_t>(classes) * static_cast<size_t>(classes), 0);
}

template <class T>
static void accumulate(std::vector<uint64_t>& counts, int k, std::span<const T> truth, std::span<const T> pred) {
  if (truth.size() != pred.size())
    throw Error("confusion matrix: " + std::to_string(truth.size()) + " labels but " + std::to_string(pred.size()) +
                " predictions");
  for (size_t i = 0; i < truth.size(); ++i) {
    int t = static_cast<int>(truth[i]), p = static_cast<int>(pred[i]);
    if (t < 0 || t >= k) continue;  // ignore label
    if (p < 0 || p >= k) throw Error("confusion matrix: prediction " + std::to_string(p) + " outside [0, " + std::to_string(k) + ")");
    ++counts[static_cast<size_t>(t * k + p)];
  }
}

void ConfusionMatrix::add(std::span<const int32_t> truth, std::span<const int32_t> predicted) {
  accumulate(counts_, classes_, truth, predicted);
}

void ConfusionMatrix::add(std::span<const uint8_t> truth, std::span<const uint8_t> predicted) {
  accumulate(counts_, classes_, truth, predicted);
}

void ConfusionMatrix::add_counts(std::span<const uint64_t> counts) {
  if (counts.size() != counts_.size()) throw Error("confusion matrix: counts of the wrong size");
  for (size_t i = 0; i < counts.size(); ++i) counts_[i] += counts[i];
}

void ConfusionMatrix::merge(const ConfusionMatrix& other) {
  if (other.classes_ != classes_) throw Error("confusion matrix: merging matrices of different sizes");
  add_counts(other.counts_);
}

uint64_t ConfusionMatrix::total() const {
  uint64_t n = 0;
  for (uint64_t c : counts_) n += c;
  return n;
}

std::vector<double> ConfusionMatrix::iou() const {
  std::vector<double> out(static_cast<size_t>(classes_));
  for (int c = 0; c < classes_; ++c) {
    uint64_t tp = at(c, c), fp = 0, fn = 0;
    for (int o = 0; o < classes_; ++o) {
      if (o == c) continue;
      fp += at(o, c);
      fn += at(c, o);
    }
    uint64_t uni = tp + fp + fn;
    out[static_cast<size_t>(c)] = uni ? double(tp) / double(uni) : NAN;
  }
  return out;
}

double ConfusionMatrix::pixel_accuracy() const {
  uint64_t tp = 0;
  for (int c = 0; c < classes_; ++c) tp += at(c, c);
  uint64_t n = total();
  return n ? double(tp) / double(n) : NAN;
}

double mean_iou(const std::vector<double>& iou, const std::vector<int>& scored) {
  double sum = 0;
  int n = 0;
  for (int c : scored) {
    double v = iou.at(static_cast<size_t>(c));
    if (std::isnan(v)) continue;
    sum += v;
    ++n;
  }
  return n ? sum / n : NAN;
}

}  // namespace heatnet::eval
