#include "heatnet/nn/resnet.hpp"

#include "heatnet/autograd/nn_functions.hpp"
#include "heatnet/error.hpp"

namespace heatnet::nn {

ResNetConfig ResNetConfig::resnet(int depth) {
  ResNetConfig c;
  switch (depth) {
    case 18: c.block = BlockKind::Basic, c.blocks = {2, 2, 2, 2}; break;
    case 34: c.block = BlockKind::Basic, c.blocks = {3, 4, 6, 3}; break;
    case 50: c.block = BlockKind::Bottleneck, c.blocks = {3, 4, 6, 3}; break;
    case 101: c.block = BlockKind::Bottleneck, c.blocks = {3, 4, 23, 3}; break;
    default: throw UsageError("ResNet depth " + std::to_string(depth) + " (choose 18, 34, 50 or 101)");
  }
  return c;
}

int ResNetConfig::stride(int layer) const {
  if (layer == 0) return 1;
  if (layer == 3 && output_stride <= 16) return 1;
  if (layer == 2 && output_stride <= 8) return 1;
  return 2;
}

int ResNetConfig::dilation(int layer, int block_index) const {
  if (output_stride != 8 && output_stride != 16 && output_stride != 32)
    throw UsageError("output stride " + std::to_string(output_stride) + " (choose 8, 16 or 32)");
  // Dilation replaces the strides given up: layer3 x2 at OS 8; layer4 x2 at OS 16, x4 at OS 8.
  int d = 1;
  if (layer == 2 && output_stride == 8) d = 2;
  if (layer == 3) d = output_stride == 8 ? 4 : output_stride == 16 ? 2 : 1;
  if (d > 1 && block_index == 0 && convention == DilationConvention::Authors) return 1;
  return d;
}

static Conv2dOptions conv(int64_t in, int64_t out, int64_t k, int64_t stride = 1, int64_t dilation = 1) {
  Conv2dOptions o;
  o.in = in, o.out = out, o.kernel = k, o.stride = stride, o.dilation = dilation;
  o.padding = k == 1 ? 0 : dilation * (k / 2);
  return o;
}

ResidualBlock::ResidualBlock(const ResNetConfig& c, int64_t in, int64_t planes, int stride_, int dilation_, Init& init)
    : kind(c.block), stride(stride_), dilation(dilation_) {
  int64_t out = planes * c.expansion();
  if (kind == BlockKind::Bottleneck) {
    conv1 = register_module("conv1", std::make_shared<Conv2d>(conv(in, planes, 1), init));
    bn1 = register_module("bn1", std::make_shared<BatchNorm2d>(planes, init));
    conv2 = register_module("conv2", std::make_shared<Conv2d>(conv(planes, planes, 3, stride, dilation), init));
    bn2 = register_module("bn2", std::make_shared<BatchNorm2d>(planes, init));
    conv3 = register_module("conv3", std::make_shared<Conv2d>(conv(planes, out, 1), init));
    bn3 = register_module("bn3", std::make_shared<BatchNorm2d>(out, init));
  } else {
    conv1 = register_module("conv1", std::make_shared<Conv2d>(conv(in, planes, 3, stride, dilation), init));
    bn1 = register_module("bn1", std::make_shared<BatchNorm2d>(planes, init));
    conv2 = register_module("conv2", std::make_shared<Conv2d>(conv(planes, planes, 3, 1, dilation), init));
    bn2 = register_module("bn2", std::make_shared<BatchNorm2d>(planes, init));
  }
  if (stride != 1 || in != out) {
    downsample = register_module("downsample", std::make_shared<Sequential>());
    downsample->add(std::make_shared<Conv2d>(conv(in, out, 1, stride), init));
    downsample->add(std::make_shared<BatchNorm2d>(out, init));
  }
}

ResNetLayer::ResNetLayer(const ResNetConfig& c, int layer, int64_t in, Init& init) {
  for (int b = 0; b < c.blocks[static_cast<size_t>(layer)]; ++b) {
    int64_t block_in = b == 0 ? in : c.out_channels(layer);
    blocks.push_back(add(std::make_shared<ResidualBlock>(c, block_in, c.planes(layer), b == 0 ? c.stride(layer) : 1,
                                                         c.dilation(layer, b), init)));
  }
}

Stem make_stem(int64_t in_channels, int64_t width, Init& init) {
  Conv2dOptions o = conv(in_channels, width, 7, 2);
  return {std::make_shared<Conv2d>(o, init), std::make_shared<BatchNorm2d>(width, init)};
}

ResNet::ResNet(const ResNetConfig& c, int64_t in_channels, Init& init) : config(c) {
  Stem stem = make_stem(in_channels, c.width, init);
  conv1 = register_module("conv1", stem.conv);
  bn1 = register_module("bn1", stem.bn);
  int64_t in = c.width;
  for (int l = 0; l < 4; ++l) {
    layers[static_cast<size_t>(l)] = register_module("layer" + std::to_string(l + 1), std::make_shared<ResNetLayer>(c, l, in, init));
    in = c.out_channels(l);
  }
}

using autograd::Var;

Var ResidualBlock::forward(const Var& x) {
  Var y = autograd::relu(bn1->forward(conv1->forward(x)));
  y = bn2->forward(conv2->forward(y));
  if (kind == BlockKind::Bottleneck) y = bn3->forward(conv3->forward(autograd::relu(y)));
  Var shortcut = x;
  if (downsample) {
    auto conv = std::static_pointer_cast<Conv2d>(downsample->items()[0]);
    auto bn = std::static_pointer_cast<BatchNorm2d>(downsample->items()[1]);
    shortcut = bn->forward(conv->forward(x));
  }
  return autograd::relu(autograd::add(y, shortcut));
}

Var ResNetLayer::forward(const Var& x) {
  Var y = x;
  for (auto& b : blocks) y = b->forward(y);
  return y;
}

Var stem_forward(Conv2d& conv, BatchNorm2d& bn, const Var& x) {
  return autograd::max_pool2d(autograd::relu(bn.forward(conv.forward(x))), ops::Pool2d::square(3, 2, 1));
}

Var ResNet::forward(const Var& x, Var* layer3_out) {
  Var y = stem_forward(*conv1, *bn1, x);
  for (size_t l = 0; l < 4; ++l) {
    y = layers[l]->forward(y);
    if (l == 2 && layer3_out) *layer3_out = y;
  }
  return y;
}

}  // namespace heatnet::nn
