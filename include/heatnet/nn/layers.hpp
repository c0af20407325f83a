#pragma once
// The parameter-holding layers networks are made of, with PyTorch's member names
// (weight, bias, running_mean, running_var, num_batches_tracked) so state dicts line up.
#include <cstdint>
#include <memory>
#include <random>

#include "heatnet/autograd/var.hpp"
#include "heatnet/nn/module.hpp"

namespace heatnet::nn {

// The authors' initialisation: conv weights N(0, 0.02), batch-norm weights N(1, 0.02),
// biases 0. Seeded, so a run is reproducible.
struct Init {
  uint32_t seed = 1;
  float conv_std = 0.02f;
  float bn_std = 0.02f;
  std::mt19937& rng();

 private:
  std::unique_ptr<std::mt19937> rng_;
};

Tensor normal_tensor(Shape shape, float mean, float std, std::mt19937& rng);

struct Conv2dOptions {
  int64_t in = 0, out = 0, kernel = 1, stride = 1, padding = 0, dilation = 1;
  bool bias = false;
};

class Conv2d : public Module {
 public:
  Conv2d(const Conv2dOptions& o, Init& init);
  const Conv2dOptions& options() const { return options_; }
  autograd::Var& weight() { return *weight_; }
  autograd::Var* bias() { return bias_; }
  autograd::Var forward(const autograd::Var& x);

 private:
  Conv2dOptions options_;
  autograd::Var* weight_ = nullptr;
  autograd::Var* bias_ = nullptr;
};

class BatchNorm2d : public Module {
 public:
  BatchNorm2d(int64_t channels, Init& init, float momentum = 0.1f, float eps = 1e-5f);
  int64_t channels() const { return channels_; }
  float momentum() const { return momentum_; }
  float eps() const { return eps_; }
  autograd::Var& weight() { return *weight_; }
  autograd::Var& bias() { return *bias_; }
  Tensor& running_mean() { return *running_mean_; }
  Tensor& running_var() { return *running_var_; }
  Tensor& num_batches_tracked() { return *num_batches_; }
  // Batch statistics in training mode (updating the running ones), running ones otherwise.
  autograd::Var forward(const autograd::Var& x);

 private:
  int64_t channels_;
  float momentum_, eps_;
  autograd::Var *weight_ = nullptr, *bias_ = nullptr;
  Tensor *running_mean_ = nullptr, *running_var_ = nullptr, *num_batches_ = nullptr;
  // num_batches_tracked counted on the host: the buffer is read back only when it was
  // replaced (construction, load_state_dict), never on every forward.
  int64_t batches_ = 0;
  std::shared_ptr<gpu::Buffer> counted_;
};

// PReLU with one shared slope (PyTorch's default, 0.25) or one per channel.
class PReLU : public Module {
 public:
  explicit PReLU(int64_t parameters = 1, float init = 0.25f);
  autograd::Var& weight() { return *weight_; }
  autograd::Var forward(const autograd::Var& x);

 private:
  autograd::Var* weight_ = nullptr;
};

// Children named "0", "1", ... as torch.nn.Sequential names them.
class Sequential : public Module {
 public:
  template <class M>
  std::shared_ptr<M> add(std::shared_ptr<M> m) {
    register_module(std::to_string(size_++), m);
    items_.push_back(m);
    return m;
  }
  const std::vector<std::shared_ptr<Module>>& items() const { return items_; }

 private:
  int size_ = 0;
  std::vector<std::shared_ptr<Module>> items_;
};

}  // namespace heatnet::nn
