#pragma once
// Module: the unit networks are built from. Parameters (autograd leaves) and buffers (running
// statistics) are registered under PyTorch-style names, and children under theirs, so the
// dotted names of a whole network ("layer1.0.bn1.running_mean") match the authors' and
// torchvision's state dicts one to one.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "heatnet/autograd/var.hpp"
#include "heatnet/tensor/tensor.hpp"

namespace heatnet::nn {

using StateDict = std::map<std::string, Tensor>;

class Module {
 public:
  virtual ~Module() = default;
  Module() = default;
  Module(const Module&) = delete;
  Module& operator=(const Module&) = delete;

  // Train/eval mode, applied to the whole subtree (batch norm and dropout read it).
  void train(bool on = true);
  void eval() { train(false); }
  bool training() const { return training_; }

  // Every parameter / buffer of the subtree, in registration order, with its dotted name.
  std::vector<std::pair<std::string, autograd::Var*>> named_parameters();
  std::vector<std::pair<std::string, Tensor*>> named_buffers();
  std::vector<autograd::Var*> parameters();
  // Elements of the parameters that are learnable (not frozen).
  int64_t learnable_parameter_count();
  int64_t parameter_count();

  // Freezing: no parameter of the subtree receives a gradient (the discriminator during the
  // segmentation update, and the other way round).
  void freeze(bool frozen = true);
  void zero_grad();

  StateDict state_dict();
  // Copies matching entries into the registered tensors. Strict: every missing, unexpected
  // and mis-shaped key is listed in one InputError (`source` names the file); non-strict:
  // the same problems are returned, and only well-shaped matches are loaded.
  struct LoadReport {
    std::vector<std::string> missing, unexpected, mismatched;
    bool clean() const { return missing.empty() && unexpected.empty() && mismatched.empty(); }
  };
  LoadReport load_state_dict(const StateDict& state, bool strict = true, const std::string& source = "state dict");

  // Adds a child from outside (containers such as the PSP stages), as torch's add_module.
  template <class M>
  std::shared_ptr<M> add_module(const std::string& name, std::shared_ptr<M> child) {
    add_child(name, child);
    return child;
  }

 protected:
  autograd::Var& register_parameter(const std::string& name, Tensor value, bool learnable = true);
  Tensor& register_buffer(const std::string& name, Tensor value);
  template <class M>
  std::shared_ptr<M> register_module(const std::string& name, std::shared_ptr<M> child) {
    add_child(name, child);
    return child;
  }

 private:
  void add_child(const std::string& name, std::shared_ptr<Module> child);
  void collect_parameters(const std::string& prefix, std::vector<std::pair<std::string, autograd::Var*>>& out);
  void collect_buffers(const std::string& prefix, std::vector<std::pair<std::string, Tensor*>>& out);

  bool training_ = true;
  // std::map would sort names; registration order is what PyTorch prints, so keep vectors.
  std::vector<std::pair<std::string, std::unique_ptr<autograd::Var>>> parameters_;
  std::vector<std::pair<std::string, std::unique_ptr<Tensor>>> buffers_;
  std::vector<std::pair<std::string, std::shared_ptr<Module>>> children_;
};

}  // namespace heatnet::nn
