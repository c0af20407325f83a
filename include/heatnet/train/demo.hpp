#pragma once
// `heatnet demo`: the whole HeatNet method on the synthetic world. Renders the data set, writes
// one config per stage under <out>/configs (the ablation V1-V6 are configs, not code paths),
// trains them in order (RGB teacher on Vistas-layout RGB, pseudo-labels, thermal teacher,
// V2-V5, V6 = stage 1 + stage 2, the distilled RGB-only model) and scores every model on the
// day and night test splits.
#include <filesystem>
#include <string>
#include <vector>

#include "heatnet/eval/report.hpp"

namespace heatnet::train {

struct DemoOptions {
  std::string preset = "small";  // tiny | small
  std::filesystem::path out = "heatnet-demo";
  uint64_t seed = 1;
  bool progress = true;
  bool ablation = true;          // V2-V5 too (V1 is the thermal teacher, V6 the HeatNet model)
};

struct DemoStage {
  std::string name;
  double first_loss = 0, last_loss = 0, seconds = 0;
  int64_t iterations = 0;
};

struct DemoResult {
  std::vector<eval::ModelRow> rows;  // M_D, M_N, V1..V6, distilled
  std::vector<DemoStage> stages;
  std::string table;                 // Markdown
  double seconds = 0;
};

DemoResult run_demo(const DemoOptions& options);

}  // namespace heatnet::train
