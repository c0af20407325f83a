#pragma once
// One optimiser over a module's learnable parameters (the ops/optim.hpp kernels, torch.optim
// semantics), its learning-rate schedule, and its state as named tensors for --resume.
#include <string>
#include <utility>
#include <vector>

#include "heatnet/io/safetensors.hpp"
#include "heatnet/nn/module.hpp"
#include "heatnet/ops/optim.hpp"
#include "heatnet/train/config.hpp"

namespace heatnet::train {

// The learning rate at an iteration: step halving per epoch (StepLR), poly per iteration, or constant.
double scheduled_lr(const OptimSpec& o, int64_t iteration, int64_t iterations_per_epoch, int64_t total_iterations);

class Optimizer {
 public:
  Optimizer(const OptimSpec& spec, nn::Module& module);
  // Updates every parameter that received a gradient.
  void step(double lr);
  // State tensors under "<prefix><param>.<slot>" (+ Adam's step counts) into `out`.
  void save(io::SafetensorsFile& out, const std::string& prefix) const;
  void load(const io::SafetensorsFile& in, const std::string& prefix, const std::string& source);

 private:
  OptimSpec spec_;
  std::vector<std::pair<std::string, autograd::Var*>> params_;
  std::vector<ops::SgdState> sgd_;
  std::vector<ops::RmspropState> rms_;
  std::vector<ops::AdamState> adam_;
};

}  // namespace heatnet::train
