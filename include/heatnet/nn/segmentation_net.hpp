#pragma once
// The segmentation networks of HeatNet as the authors coded them: an encoder `feats`
// (single-modality ResNet, or the late-fusion RGB-T encoder with replicated stem, layer1 and
// layer2 for thermal, concatenated before layer3), the PSP head `psp`, three upsampling blocks
// `up_1..3` and the classifier `final`. See REFERENCE.md, "Networks as coded by the authors".
#include <memory>
#include <string>
#include <vector>

#include "heatnet/nn/resnet.hpp"

namespace heatnet::nn {

enum class Modality { Rgb, Thermal, RgbtLateFusion, RgbtEarlyFusion };
const char* modality_name(Modality m);
int64_t modality_channels(Modality m);  // image channels the network reads

struct HeadConfig {
  std::vector<int> bins{1, 2, 3, 6};
  int64_t bottleneck = 1024;                 // 1x1 conv after the pyramid concat (with bias)
  std::vector<int64_t> up{256, 64, 64};      // up_1..3 output channels
  float dropout_bottleneck = 0.3f, dropout_up = 0.15f;
};

struct SegmentationConfig {
  ResNetConfig backbone = ResNetConfig::resnet(50);
  Modality modality = Modality::RgbtLateFusion;
  HeadConfig head;
  int64_t classes = 13;
};

// feats for RGB-T late fusion: conv1/bn1 (RGB, 3 ch), conv1_2/bn1_2 (thermal, 1 ch), layer1,
// layer1_2, layer2, layer2_2, then shared layer3 (input: both layer2 outputs concatenated) and
// layer4. Shared max pool (no parameters).
class LateFusionEncoder : public Module {
 public:
  LateFusionEncoder(const ResNetConfig& c, Init& init);
  autograd::Var forward(const autograd::Var& rgb, const autograd::Var& thermal);
  ResNetConfig config;
  std::shared_ptr<Conv2d> conv1, conv1_2;
  std::shared_ptr<BatchNorm2d> bn1, bn1_2;
  std::shared_ptr<ResNetLayer> layer1, layer1_2, layer2, layer2_2, layer3, layer4;
};

// psp: stages.i = (AdaptiveAvgPool(bin), 1x1 conv C->C no bias), then bottleneck 1x1 conv
// (C * (bins + 1) -> bottleneck, bias).
class PyramidPooling : public Module {
 public:
  PyramidPooling(int64_t in, const HeadConfig& h, Init& init);
  // Each bin pooled, convolved and upsampled back (bilinear, align_corners false), concatenated
  // before the input, then the bottleneck conv and ReLU.
  autograd::Var forward(const autograd::Var& x);
  std::vector<int> bins;
  std::vector<std::shared_ptr<Conv2d>> stage_convs;
  std::shared_ptr<Conv2d> bottleneck;
};

// up_k: x2 bilinear, then conv = (3x3 conv with bias, BN, PReLU with one slope).
class UpsampleBlock : public Module {
 public:
  UpsampleBlock(int64_t in, int64_t out, Init& init);
  autograd::Var forward(const autograd::Var& x);
  std::shared_ptr<Conv2d> conv3x3;
  std::shared_ptr<BatchNorm2d> bn;
  std::shared_ptr<PReLU> prelu;
};

class SegmentationNet : public Module {
 public:
  SegmentationNet(const SegmentationConfig& c, Init& init);
  // Logits (N, classes, H, W) at the input's resolution. `thermal` is used by the RGB-T
  // networks (late fusion: its own stem; early fusion: concatenated as a fourth channel);
  // a thermal-only network takes its image as `image`.
  autograd::Var forward(const autograd::Var& image, const autograd::Var& thermal = {});
  uint64_t dropout_seed = 1;  // advanced by every training forward
  SegmentationConfig config;
  std::shared_ptr<ResNet> resnet;               // single modality or early fusion
  std::shared_ptr<LateFusionEncoder> late;      // RGB-T late fusion
  std::shared_ptr<PyramidPooling> psp;
  std::array<std::shared_ptr<UpsampleBlock>, 3> up;
  std::shared_ptr<Conv2d> final_conv;
};

// AdaptSegNet's FCDiscriminator: conv1..conv4 (4x4, stride 2, pad 1, bias; LeakyReLU 0.2
// after each) with 64, 128, 256, 512 channels, then `classifier` to one channel.
class FCDiscriminator : public Module {
 public:
  FCDiscriminator(int64_t classes, Init& init, int64_t ndf = 64);
  // One score per 1/32 cell; with `upsample_to_input` resized bilinearly to the input size
  // (the authors' code).
  autograd::Var forward(const autograd::Var& x, bool upsample_to_input = false);
  std::array<std::shared_ptr<Conv2d>, 5> convs;
};

}  // namespace heatnet::nn
