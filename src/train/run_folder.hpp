#pragma once
// The files of a run folder other than checkpoints: CSV logs and the progress bar.
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "heatnet/train/pictures.hpp"

namespace heatnet::train {

// Appends one row to a CSV file, writing the header first if the file is new.
void append_csv(const std::filesystem::path& path, const std::string& header, const std::string& row);
// Columns of a CSV file by header name, as numbers (NaN where unparsable).
std::vector<Curve> read_csv_columns(const std::filesystem::path& path, const std::string& x_column,
                                    const std::vector<std::string>& y_columns);

class ProgressBar {
 public:
  ProgressBar(std::string label, int64_t start, int64_t total, bool enabled);
  void update(int64_t done, const std::string& detail);
  void finish();

 private:
  std::string label_;
  int64_t start_, total_;
  bool enabled_, tty_;
  std::chrono::steady_clock::time_point t0_, last_;
  int last_decile_ = -1;
};

}  // namespace heatnet::train
