#include "heatnet/autograd/var.hpp"

#include <algorithm>
#include <atomic>
#include <unordered_set>

#include "heatnet/error.hpp"
#include "heatnet/ops/elementwise.hpp"

namespace heatnet::autograd {

namespace {
std::atomic<int64_t> g_live_nodes{0};
std::atomic<uint64_t> g_sequence{0};
thread_local bool g_grad_enabled = true;
}  // namespace

// An input edge: the producing node of a non-leaf input, or the leaf's state.
struct Edge {
  std::shared_ptr<Node> node;
  std::shared_ptr<VarState> leaf;
};

struct Node {
  uint64_t sequence = 0;
  const char* op = "";
  std::vector<Edge> inputs;
  std::vector<Shape> input_shapes;
  BackwardFn backward;
  Tensor grad;  // gradient arriving at this node's output during backward
  Node() { ++g_live_nodes; }
  ~Node() { --g_live_nodes; }
};

int64_t live_nodes() { return g_live_nodes.load(); }

Var::Var(Tensor value, bool requires_grad, std::string name) : state_(std::make_shared<VarState>()) {
  state_->value = std::move(value);
  state_->requires_grad = requires_grad;
  state_->name = std::move(name);
}

static const Tensor& undefined_tensor() {
  static const Tensor t;
  return t;
}

const Tensor& Var::value() const {
  if (!state_) throw Error("use of an undefined Var");
  return state_->value;
}

const Tensor& Var::grad() const { return state_ ? state_->grad : undefined_tensor(); }

bool Var::requires_grad() const { return state_ && (state_->requires_grad || state_->node); }

void Var::set_requires_grad(bool on) {
  if (!state_) throw Error("set_requires_grad on an undefined Var");
  if (state_->node) throw Error("set_requires_grad: only leaves (parameters, inputs) can be frozen");
  state_->requires_grad = on;
  if (!on) state_->grad = Tensor();
}

void Var::zero_grad() {
  if (state_) state_->grad = Tensor();
}

void Var::set_value(Tensor value) {
  if (!state_) throw Error("set_value on an undefined Var");
  state_->value = std::move(value);
}

bool grad_enabled() { return g_grad_enabled; }
NoGrad::NoGrad() : previous_(g_grad_enabled) { g_grad_enabled = false; }
NoGrad::~NoGrad() { g_grad_enabled = previous_; }

Var record(Tensor output, const std::vector<Var>& inputs, BackwardFn backward, const char* op_name) {
  Var out(std::move(output));
  bool needed = g_grad_enabled && std::any_of(inputs.begin(), inputs.end(), [](const Var& v) { return v.requires_grad(); });
  if (!needed) return out;
  auto node = std::make_shared<Node>();
  node->sequence = ++g_sequence;
  node->op = op_name;
  node->backward = std::move(backward);
  for (const Var& v : inputs) {
    Edge e;
    if (v.requires_grad()) {
      if (v.state()->node) e.node = v.state()->node;
      else e.leaf = v.state();
    }
    node->inputs.push_back(std::move(e));
    node->input_shapes.push_back(v.value().shape());
  }
  out.state_->node = std::move(node);
  return out;
}

static void accumulate(Tensor& slot, const Tensor& g) {
  // Out of place: the same gradient tensor may have been handed to several inputs.
  slot = slot.defined() ? ops::add(slot, g) : g;
}

void backward(const Var& loss, Tensor seed) {
  if (!loss.defined()) throw Error("backward of an undefined Var");
  const auto& root = loss.state()->node;
  if (!root) {
    if (!loss.state()->requires_grad) throw Error("backward: the loss does not depend on anything that needs a gradient");
    accumulate(loss.state()->grad, seed.defined() ? seed : Tensor::full(loss.shape(), 1.0f));
    return;
  }
  if (!root->backward) throw Error("backward: this graph was already run backward (its activations are freed)");
  if (!seed.defined()) seed = Tensor::full(loss.shape(), 1.0f);
  if (seed.shape() != loss.shape())
    throw Error("backward: seed " + shape_string(seed.shape()) + " for a loss of " + shape_string(loss.shape()));

  // Every node reachable from the loss, newest first: the tape order reversed.
  // Held as shared_ptr: dismantling edges below must not free a node still in the list.
  std::vector<std::shared_ptr<Node>> order;
  std::unordered_set<Node*> seen;
  std::vector<std::shared_ptr<Node>> stack{root};
  while (!stack.empty()) {
    std::shared_ptr<Node> n = std::move(stack.back());
    stack.pop_back();
    if (!seen.insert(n.get()).second) continue;
    for (const Edge& e : n->inputs)
      if (e.node && e.node->backward) stack.push_back(e.node);
    order.push_back(std::move(n));
  }
  std::sort(order.begin(), order.end(), [](auto& a, auto& b) { return a->sequence > b->sequence; });

  root->grad = std::move(seed);
  for (const auto& n : order) {
    if (!n->grad.defined()) continue;  // nothing flowed here
    std::vector<Tensor> grads = n->backward(n->grad);
    if (grads.size() != n->inputs.size())
      throw Error(std::string("backward of ") + n->op + " returned " + std::to_string(grads.size()) +
                  " gradients for " + std::to_string(n->inputs.size()) + " inputs");
    for (size_t i = 0; i < grads.size(); ++i) {
      Edge& e = n->inputs[i];
      if (!grads[i].defined() || (!e.node && !e.leaf)) continue;
      if (grads[i].shape() != n->input_shapes[i])
        throw Error(std::string("backward of ") + n->op + ": gradient " + shape_string(grads[i].shape()) +
                    " for input " + std::to_string(i) + " of shape " + shape_string(n->input_shapes[i]));
      if (e.node) accumulate(e.node->grad, grads[i]);
      else if (e.leaf->requires_grad) accumulate(e.leaf->grad, grads[i]);
    }
    // Last use of this node: free what it saved and the gradient that reached it.
    n->backward = nullptr;
    n->grad = Tensor();
  }
  for (const auto& n : order) {  // dismantle the graph (branches nothing flowed into too)
    n->backward = nullptr;
    n->inputs.clear();
  }
}

}  // namespace heatnet::autograd
