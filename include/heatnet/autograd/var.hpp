#pragma once
// Reverse-mode autograd. A Var is a Tensor that may need a gradient. Ops on Vars record a
// Node (the op's backward closure plus edges to its inputs) when grad mode is on and some
// input needs a gradient; nodes carry a sequence number, and that order is the tape:
// backward() runs the nodes reachable from the loss newest-first, accumulates gradients for
// tensors used more than once, and frees each node's saved activations right after it ran.
// The graph is owned by the Vars (no global list), so a forward whose result is dropped
// frees itself.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "heatnet/tensor/tensor.hpp"

namespace heatnet::autograd {

struct Node;

struct VarState {
  Tensor value;
  Tensor grad;                  // accumulated gradient of a leaf that requires it
  bool requires_grad = false;
  std::shared_ptr<Node> node;   // the op that produced this value; null for leaves
  std::string name;             // parameter name, for error messages
};

class Var {
 public:
  Var() = default;
  explicit Var(Tensor value, bool requires_grad = false, std::string name = {});

  bool defined() const { return state_ != nullptr; }
  const Tensor& value() const;
  // The gradient after backward(): a leaf's accumulated gradient; undefined if none arrived.
  const Tensor& grad() const;
  bool requires_grad() const;     // a leaf that wants a gradient, or the result of such an op
  bool is_leaf() const { return state_ && !state_->node; }
  void set_requires_grad(bool on);  // leaves only: freezing a parameter
  void zero_grad();                 // drops the accumulated gradient
  void set_value(Tensor value);     // optimisers replace a leaf's value in place of editing it
  const Shape& shape() const { return value().shape(); }
  const std::shared_ptr<VarState>& state() const { return state_; }

 private:
  friend Var record(Tensor, const std::vector<Var>&, std::function<std::vector<Tensor>(const Tensor&)>,
                    const char*);
  std::shared_ptr<VarState> state_;
};

// One gradient per input (an undefined Tensor where an input needs none), given the gradient
// of the op's output. The closure owns whatever the op saved for backward.
using BackwardFn = std::function<std::vector<Tensor>(const Tensor& grad_output)>;

// Wraps an op's output. Records a node if grad mode is on and any input requires a gradient;
// otherwise the closure is dropped at once and nothing is kept.
Var record(Tensor output, const std::vector<Var>& inputs, BackwardFn backward, const char* op_name);

// Runs backward from `loss`. `seed` defaults to ones of the loss's shape. Each recorded node
// runs once; running backward twice through the same graph is an error.
void backward(const Var& loss, Tensor seed = {});

// Grad mode: on by default; NoGrad turns it off for its scope (teachers, evaluation).
bool grad_enabled();
class NoGrad {
 public:
  NoGrad();
  ~NoGrad();
  NoGrad(const NoGrad&) = delete;
  NoGrad& operator=(const NoGrad&) = delete;

 private:
  bool previous_;
};

// Nodes alive now (tests check that graphs free themselves).
int64_t live_nodes();

}  // namespace heatnet::autograd
