#include "heatnet/nn/module.hpp"

#include <algorithm>
#include <set>

#include "heatnet/error.hpp"
#include "heatnet/gpu/device.hpp"
#include "heatnet/gpu/stream.hpp"

namespace heatnet::nn {

static void check_name(const std::string& name) {
  if (name.empty() || name.find('.') != std::string::npos)
    throw Error("module member name '" + name + "' must be non-empty and contain no '.'");
}

autograd::Var& Module::register_parameter(const std::string& name, Tensor value, bool learnable) {
  check_name(name);
  parameters_.emplace_back(name, std::make_unique<autograd::Var>(std::move(value), learnable, name));
  return *parameters_.back().second;
}

Tensor& Module::register_buffer(const std::string& name, Tensor value) {
  check_name(name);
  buffers_.emplace_back(name, std::make_unique<Tensor>(std::move(value)));
  return *buffers_.back().second;
}

void Module::add_child(const std::string& name, std::shared_ptr<Module> child) {
  check_name(name);
  if (!child) throw Error("register_module('" + name + "'): null module");
  children_.emplace_back(name, std::move(child));
}

void Module::train(bool on) {
  training_ = on;
  for (auto& [name, child] : children_) child->train(on);
}

void Module::collect_parameters(const std::string& prefix, std::vector<std::pair<std::string, autograd::Var*>>& out) {
  for (auto& [name, p] : parameters_) out.emplace_back(prefix + name, p.get());
  for (auto& [name, child] : children_) child->collect_parameters(prefix + name + ".", out);
}

void Module::collect_buffers(const std::string& prefix, std::vector<std::pair<std::string, Tensor*>>& out) {
  for (auto& [name, b] : buffers_) out.emplace_back(prefix + name, b.get());
  for (auto& [name, child] : children_) child->collect_buffers(prefix + name + ".", out);
}

std::vector<std::pair<std::string, autograd::Var*>> Module::named_parameters() {
  std::vector<std::pair<std::string, autograd::Var*>> out;
  collect_parameters("", out);
  return out;
}

std::vector<std::pair<std::string, Tensor*>> Module::named_buffers() {
  std::vector<std::pair<std::string, Tensor*>> out;
  collect_buffers("", out);
  return out;
}

std::vector<autograd::Var*> Module::parameters() {
  std::vector<autograd::Var*> out;
  for (auto& [name, p] : named_parameters()) out.push_back(p);
  return out;
}

int64_t Module::learnable_parameter_count() {
  int64_t n = 0;
  for (auto& [name, p] : named_parameters())
    if (p->requires_grad()) n += p->value().numel();
  return n;
}

int64_t Module::parameter_count() {
  int64_t n = 0;
  for (auto& [name, p] : named_parameters()) n += p->value().numel();
  return n;
}

void Module::freeze(bool frozen) {
  for (auto& [name, p] : named_parameters()) p->set_requires_grad(!frozen);
}

void Module::zero_grad() {
  for (auto& [name, p] : named_parameters()) p->zero_grad();
}

StateDict Module::state_dict() {
  StateDict out;
  for (auto& [name, p] : named_parameters()) out[name] = p->value();
  for (auto& [name, b] : named_buffers()) out[name] = *b;
  return out;
}

Module::LoadReport Module::load_state_dict(const StateDict& state, bool strict, const std::string& source) {
  LoadReport report;
  std::set<std::string> known;
  // First pass: judge every entry; nothing is changed until the whole load is known to fit.
  auto judge = [&](const std::string& name, const Tensor& target) -> const Tensor* {
    known.insert(name);
    auto it = state.find(name);
    if (it == state.end()) {
      report.missing.push_back(name);
      return nullptr;
    }
    const Tensor& src = it->second;
    if (src.shape() != target.shape() || src.dtype() != target.dtype()) {
      report.mismatched.push_back(name + " (file " + shape_string(src.shape()) + " " + dtype_name(src.dtype()) +
                                  ", model " + shape_string(target.shape()) + " " + dtype_name(target.dtype()) + ")");
      return nullptr;
    }
    return &src;
  };
  std::vector<std::pair<autograd::Var*, const Tensor*>> params;
  std::vector<std::pair<Tensor*, const Tensor*>> buffers;
  for (auto& [name, p] : named_parameters())
    if (const Tensor* src = judge(name, p->value())) params.emplace_back(p, src);
  for (auto& [name, b] : named_buffers())
    if (const Tensor* src = judge(name, *b)) buffers.emplace_back(b, src);
  for (const auto& [name, t] : state)
    if (!known.count(name)) report.unexpected.push_back(name);
  if (strict && !report.clean()) {
    std::string msg = source + ": does not match the model:";
    auto list = [&](const char* what, const std::vector<std::string>& v) {
      if (v.empty()) return;
      msg += " " + std::to_string(v.size()) + " " + what + " (";
      for (size_t i = 0; i < v.size(); ++i) msg += (i ? ", " : "") + v[i];
      msg += ");";
    };
    list("missing", report.missing);
    list("unexpected", report.unexpected);
    list("mis-shaped", report.mismatched);
    msg.pop_back();
    throw InputError(msg);
  }
  // Copies, so the module never aliases the caller's tensors.
  for (auto& [p, src] : params) p->set_value(src->clone());
  for (auto& [b, src] : buffers) *b = src->clone();
  return report;
}

}  // namespace heatnet::nn
