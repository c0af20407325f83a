#include "heatnet/train/optimizer.hpp"

#include <cmath>

#include "heatnet/error.hpp"

namespace heatnet::train {

double scheduled_lr(const OptimSpec& o, int64_t iteration, int64_t per_epoch, int64_t total) {
  if (o.schedule == "constant") return o.lr;
  if (o.schedule == "poly") {
    double f = total > 0 ? 1.0 - double(iteration) / double(total) : 1.0;
    return o.lr * std::pow(std::max(0.0, f), double(o.poly_power));
  }
  int64_t epoch = iteration / std::max<int64_t>(1, per_epoch);
  return o.lr * std::pow(double(o.gamma), double(epoch / o.step_epochs));
}

Optimizer::Optimizer(const OptimSpec& spec, nn::Module& module) : spec_(spec) {
  for (auto& [name, p] : module.named_parameters())
    if (p->requires_grad()) params_.emplace_back(name, p);
  sgd_.resize(params_.size());
  rms_.resize(params_.size());
  adam_.resize(params_.size());
}

void Optimizer::step(double lr) {
  for (size_t i = 0; i < params_.size(); ++i) {
    autograd::Var& p = *params_[i].second;
    if (!p.grad().defined()) continue;
    if (spec_.name == "sgd") {
      ops::SgdOptions o;
      o.lr = float(lr), o.momentum = spec_.momentum, o.dampening = spec_.dampening;
      o.weight_decay = spec_.weight_decay, o.nesterov = spec_.nesterov;
      ops::sgd_step(p.value(), p.grad(), sgd_[i], o);
    } else if (spec_.name == "rmsprop") {
      ops::RmspropOptions o;
      o.lr = float(lr), o.alpha = spec_.alpha, o.eps = spec_.eps, o.weight_decay = spec_.weight_decay;
      o.momentum = spec_.momentum, o.centered = spec_.centered;
      ops::rmsprop_step(p.value(), p.grad(), rms_[i], o);
    } else {
      ops::AdamOptions o;
      o.lr = float(lr), o.beta1 = spec_.beta1, o.beta2 = spec_.beta2, o.eps = spec_.eps;
      o.weight_decay = spec_.weight_decay, o.amsgrad = spec_.amsgrad, o.decoupled = spec_.name == "adamw";
      ops::adam_step(p.value(), p.grad(), adam_[i], o);
    }
  }
}

namespace {
void put(io::SafetensorsFile& out, const std::string& name, const Tensor& t) {
  if (!t.defined()) return;
  std::vector<int64_t> shape(t.shape().begin(), t.shape().end());
  out.tensors[name] = io::StoredTensor::from_float(shape, t.to_vector<float>());
}
void take(const io::SafetensorsFile& in, const std::string& name, Tensor& t) {
  auto it = in.tensors.find(name);
  if (it == in.tensors.end()) return;
  Shape shape(it->second.shape.begin(), it->second.shape.end());
  t = Tensor::from<float>(shape, it->second.to_float());
}
}  // namespace

void Optimizer::save(io::SafetensorsFile& out, const std::string& prefix) const {
  for (size_t i = 0; i < params_.size(); ++i) {
    const std::string n = prefix + params_[i].first + ".";
    put(out, n + "momentum_buffer", sgd_[i].momentum_buffer);
    put(out, n + "square_avg", rms_[i].square_avg);
    put(out, n + "grad_avg", rms_[i].grad_avg);
    put(out, n + "rms_momentum_buffer", rms_[i].momentum_buffer);
    put(out, n + "exp_avg", adam_[i].exp_avg);
    put(out, n + "exp_avg_sq", adam_[i].exp_avg_sq);
    put(out, n + "max_exp_avg_sq", adam_[i].max_exp_avg_sq);
    if (adam_[i].step > 0) out.tensors[n + "step"] = io::StoredTensor::from_int64({}, {adam_[i].step});
  }
}

void Optimizer::load(const io::SafetensorsFile& in, const std::string& prefix, const std::string& source) {
  for (size_t i = 0; i < params_.size(); ++i) {
    const std::string n = prefix + params_[i].first + ".";
    take(in, n + "momentum_buffer", sgd_[i].momentum_buffer);
    take(in, n + "square_avg", rms_[i].square_avg);
    take(in, n + "grad_avg", rms_[i].grad_avg);
    take(in, n + "rms_momentum_buffer", rms_[i].momentum_buffer);
    take(in, n + "exp_avg", adam_[i].exp_avg);
    take(in, n + "exp_avg_sq", adam_[i].exp_avg_sq);
    take(in, n + "max_exp_avg_sq", adam_[i].max_exp_avg_sq);
    auto it = in.tensors.find(n + "step");
    if (it != in.tensors.end()) adam_[i].step = it->second.to_int64().at(0);
    for (const Tensor* t : {&sgd_[i].momentum_buffer, &rms_[i].square_avg, &adam_[i].exp_avg})
      if (t->defined() && t->shape() != params_[i].second->shape())
        throw InputError(source + ": optimiser state of " + params_[i].first + " has the wrong shape");
  }
}

}  // namespace heatnet::train
