#pragma once
// `heatnet train`: one stage of the HeatNet method from a TrainConfig, in a run folder:
//   config.json                the resolved configuration
//   checkpoints/latest.safetensors, state.safetensors (optimisers, discriminator, counters),
//   checkpoints/best.safetensors (best combined mIoU), written atomically
//   metrics.csv, eval.csv      losses per log interval, mIoU per evaluation
//   curves.png                 loss and mIoU curves; samples/day.png, samples/night.png
// The loss terms come from the config: day cross entropy to the labels; night cross entropy to
// a teacher's argmax (optionally weighted by its confidence); the LSGAN adversarial term with
// alternating discriminator / segmentation iterations. A NaN or infinite loss stops the run
// with the iteration number.
#include <filesystem>
#include <string>

#include "heatnet/eval/report.hpp"
#include "heatnet/train/config.hpp"

namespace heatnet::train {

struct RunOptions {
  std::filesystem::path out;  // the run folder
  bool resume = false;        // continue from out/checkpoints/latest + state
  bool progress = true;       // progress bar on stderr
};

struct RunResult {
  int64_t iterations = 0;        // done at the end (total over resumes)
  double first_loss = 0, last_loss = 0;  // mean segmentation loss of the first and last log interval
  eval::ModelRow last, best;     // scores of the final and of the best evaluation
  std::filesystem::path best_checkpoint, latest_checkpoint;
  double seconds = 0;            // this invocation's wall time
};

// Validates everything (paths, checkpoints, architectures) before the first iteration.
RunResult run_training(const TrainConfig& config, const RunOptions& options);

}  // namespace heatnet::train
