#pragma once
// A confusion matrix over a whole split (rows: ground truth, columns: prediction) and the IoU
// figures drawn from it. One matrix per split, never a mean of per-image IoUs (REFERENCE).
#include <cstdint>
#include <span>
#include <vector>

namespace heatnet::eval {

class ConfusionMatrix {
 public:
  explicit ConfusionMatrix(int classes);
  int classes() const { return classes_; }
  // Counts pixel pairs; ground-truth labels outside [0, classes) (the ignore id) are skipped,
  // predictions outside it are an error (a network never predicts them).
  void add(std::span<const int32_t> truth, std::span<const int32_t> predicted);
  void add(std::span<const uint8_t> truth, std::span<const uint8_t> predicted);
  void add_counts(std::span<const uint64_t> counts);  // a K*K matrix from the GPU kernel
  void merge(const ConfusionMatrix& other);
  uint64_t at(int truth, int predicted) const { return counts_[static_cast<size_t>(truth * classes_ + predicted)]; }
  uint64_t total() const;

  // IoU = TP / (TP + FP + FN) per class; NaN where the union is empty.
  std::vector<double> iou() const;
  double pixel_accuracy() const;

 private:
  int classes_;
  std::vector<uint64_t> counts_;
};

// Mean over the listed classes, skipping NaN entries; NaN if all are NaN.
double mean_iou(const std::vector<double>& iou, const std::vector<int>& scored);

}  // namespace heatnet::eval
