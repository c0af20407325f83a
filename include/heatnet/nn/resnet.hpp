#pragma once
// ResNet 18/34 (basic blocks) and 50/101 (bottlenecks) with torchvision's names (conv1 bn1
// layer1..4, blocks conv1 bn1 conv2 bn2 [conv3 bn3] downsample.0/.1; stride on the 3x3 conv2),
// no fc. Output stride 32, 16 or 8 by trading the strides of layer4 / layer3 for dilation.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "heatnet/nn/layers.hpp"

namespace heatnet::nn {

enum class BlockKind { Basic, Bottleneck };

// How a dilated layer spreads its dilation over its blocks.
enum class DilationConvention {
  Authors,    // block 0 undilated, blocks 1..n dilated (the HeatNet code's quirk)
  AllBlocks,  // every block dilated (DeepLab / hszhao semseg)
};

struct ResNetConfig {
  BlockKind block = BlockKind::Bottleneck;
  std::array<int, 4> blocks{3, 4, 6, 3};
  int64_t width = 64;  // channels of the stem and layer1 planes; torchvision's 64
  int output_stride = 8;
  DilationConvention convention = DilationConvention::Authors;

  static ResNetConfig resnet(int depth);  // 18, 34, 50, 101
  int expansion() const { return block == BlockKind::Bottleneck ? 4 : 1; }
  int64_t planes(int layer) const { return width << layer; }             // layer 0..3
  int64_t out_channels(int layer) const { return planes(layer) * expansion(); }
  int stride(int layer) const;    // of block 0
  int dilation(int layer, int block) const;
};

class ResidualBlock : public Module {
 public:
  ResidualBlock(const ResNetConfig& c, int64_t in, int64_t planes, int stride, int dilation, Init& init);
  autograd::Var forward(const autograd::Var& x);
  BlockKind kind;
  int stride, dilation;
  std::shared_ptr<Conv2d> conv1, conv2, conv3;
  std::shared_ptr<BatchNorm2d> bn1, bn2, bn3;
  std::shared_ptr<Sequential> downsample;  // null for an identity shortcut
};

// One stage: blocks named "0", "1", ...
class ResNetLayer : public Sequential {
 public:
  ResNetLayer(const ResNetConfig& c, int layer, int64_t in, Init& init);
  autograd::Var forward(const autograd::Var& x);
  std::vector<std::shared_ptr<ResidualBlock>> blocks;
};

// Stem: conv1 7x7/2 (in_channels) + bn1; the max pool 3x3/2/1 has no parameters.
struct Stem {
  std::shared_ptr<Conv2d> conv;
  std::shared_ptr<BatchNorm2d> bn;
};
// conv -> bn -> relu -> max pool 3x3 / 2 / 1.
autograd::Var stem_forward(Conv2d& conv, BatchNorm2d& bn, const autograd::Var& x);
Stem make_stem(int64_t in_channels, int64_t width, Init& init);

class ResNet : public Module {
 public:
  ResNet(const ResNetConfig& c, int64_t in_channels, Init& init);
  // Features after layer4 (and layer3's in `layer3_out` if given, for auxiliary heads).
  autograd::Var forward(const autograd::Var& x, autograd::Var* layer3_out = nullptr);
  ResNetConfig config;
  std::shared_ptr<Conv2d> conv1;
  std::shared_ptr<BatchNorm2d> bn1;
  std::array<std::shared_ptr<ResNetLayer>, 4> layers;
};

}  // namespace heatnet::nn
