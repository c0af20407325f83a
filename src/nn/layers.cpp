#include "heatnet/nn/layers.hpp"

#include "heatnet/autograd/nn_functions.hpp"
#include "heatnet/error.hpp"
#include "heatnet/gpu/device.hpp"
#include "heatnet/gpu/stream.hpp"

namespace heatnet::nn {

std::mt19937& Init::rng() {
  if (!rng_) rng_ = std::make_unique<std::mt19937>(seed);
  return *rng_;
}

Tensor normal_tensor(Shape shape, float mean, float std, std::mt19937& rng) {
  std::normal_distribution<float> dist(mean, std);
  std::vector<float> v(static_cast<size_t>(shape_numel(shape)));
  for (auto& x : v) x = dist(rng);
  return Tensor::from<float>(std::move(shape), v);
}

Conv2d::Conv2d(const Conv2dOptions& o, Init& init) : options_(o) {
  if (o.in <= 0 || o.out <= 0 || o.kernel <= 0 || o.stride <= 0 || o.dilation <= 0 || o.padding < 0)
    throw Error("Conv2d: bad options (in " + std::to_string(o.in) + ", out " + std::to_string(o.out) + ")");
  weight_ = &register_parameter("weight", normal_tensor({o.out, o.in, o.kernel, o.kernel}, 0, init.conv_std, init.rng()));
  if (o.bias) bias_ = &register_parameter("bias", Tensor::zeros({o.out}));
}

BatchNorm2d::BatchNorm2d(int64_t channels, Init& init, float momentum, float eps)
    : channels_(channels), momentum_(momentum), eps_(eps) {
  weight_ = &register_parameter("weight", normal_tensor({channels}, 1, init.bn_std, init.rng()));
  bias_ = &register_parameter("bias", Tensor::zeros({channels}));
  running_mean_ = &register_buffer("running_mean", Tensor::zeros({channels}));
  running_var_ = &register_buffer("running_var", Tensor::full({channels}, 1.0f));
  num_batches_ = &register_buffer("num_batches_tracked", Tensor::zeros({}, DType::I64));
}

PReLU::PReLU(int64_t parameters, float init) {
  weight_ = &register_parameter("weight", Tensor::full({parameters}, init));
}

autograd::Var Conv2d::forward(const autograd::Var& x) {
  ops::Conv2dParams p;
  p.stride_h = p.stride_w = static_cast<int>(options_.stride);
  p.pad_h = p.pad_w = static_cast<int>(options_.padding);
  p.dilation_h = p.dilation_w = static_cast<int>(options_.dilation);
  return autograd::conv2d(x, *weight_, bias_ ? *bias_ : autograd::Var(), p);
}

autograd::Var BatchNorm2d::forward(const autograd::Var& x) {
  if (training()) {
    if (num_batches_->storage() != counted_) {
      batches_ = num_batches_->to_vector<int64_t>()[0];
      counted_ = num_batches_->storage();
    }
    ++batches_;
    num_batches_->upload(&batches_);  // mapped: a memcpy; staged: a recorded copy, no wait
  }
  return autograd::batch_norm(x, *weight_, *bias_, *running_mean_, *running_var_, training(), momentum_, eps_);
}

autograd::Var PReLU::forward(const autograd::Var& x) { return autograd::prelu(x, *weight_); }

}  // namespace heatnet::nn
