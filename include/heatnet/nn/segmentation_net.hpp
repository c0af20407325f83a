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

// Authors: the Lextal PSP head HeatNet's code uses (psp, up_1..3, final). Zhao: the paper's
// PSPNet (hszhao/semseg names: ppm.features.i = pool, 1x1 conv, BN, ReLU; cls and aux = 3x3
// conv, BN, ReLU, Dropout2d, 1x1 conv; bilinear with align_corners=True), with an auxiliary
// classifier on layer3 whose loss the paper weights 0.4.
enum class HeadKind { Authors, Zhao };

struct HeadConfig {
  HeadKind kind = HeadKind::Authors;
  std::vector<int> bins{1, 2, 3, 6};
  int64_t bottleneck = 1024;                 // 1x1 conv after the pyramid concat (with bias)
  std::vector<int64_t> up{256, 64, 64};      // up_1..3 output channels
  float dropout_bottleneck = 0.3f, dropout_up = 0.15f;
  // Zhao only: pyramid branch channels, cls and aux hidden channels (512, 512, 256 on ResNet-50).
  int64_t reduction = 512, classifier = 512, aux = 256;
  float dropout_classifier = 0.1f, aux_weight = 0.4f;
  // The paper's head scaled to a backbone: features / 4, features / 4, layer3 channels / 4.
  static HeadConfig zhao(const ResNetConfig& backbone);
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
  autograd::Var forward(const autograd::Var& rgb, const autograd::Var& thermal, autograd::Var* layer3_out = nullptr);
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

// The paper's pyramid pooling: features.i = (pool, 1x1 conv no bias, BN, ReLU); the input
// first, then each branch upsampled (align_corners=True).
class ZhaoPyramidPooling : public Module {
 public:
  ZhaoPyramidPooling(int64_t in, const HeadConfig& h, Init& init);
  autograd::Var forward(const autograd::Var& x);
  std::vector<int> bins;
  std::vector<std::shared_ptr<Conv2d>> convs;
  std::vector<std::shared_ptr<BatchNorm2d>> bns;
};

// 0: 3x3 conv (no bias), 1: BN, 2: ReLU, 3: Dropout2d, 4: 1x1 conv to the classes (bias).
class ZhaoClassifier : public Module {
 public:
  ZhaoClassifier(int64_t in, int64_t hidden, int64_t classes, Init& init);
  autograd::Var forward(const autograd::Var& x, float dropout, uint64_t seed);
  std::shared_ptr<Conv2d> conv3x3, conv1x1;
  std::shared_ptr<BatchNorm2d> bn;
};

class SegmentationNet : public Module {
 public:
  SegmentationNet(const SegmentationConfig& c, Init& init);
  // Logits (N, classes, H, W) at the input's resolution. `thermal` is used by the RGB-T
  // networks (late fusion: its own stem; early fusion: concatenated as a fourth channel);
  // a thermal-only network takes its image as `image`. With the Zhao head, `aux` (if given)
  // receives the auxiliary classifier's logits at the same size (train on
  // CE(main) + head.aux_weight * CE(aux)); the authors' head leaves it undefined.
  autograd::Var forward(const autograd::Var& image, const autograd::Var& thermal = {}, autograd::Var* aux = nullptr);
  uint64_t dropout_seed = 1;  // advanced by every training forward
  SegmentationConfig config;
  std::shared_ptr<ResNet> resnet;               // single modality or early fusion
  std::shared_ptr<LateFusionEncoder> late;      // RGB-T late fusion
  // Authors' head
  std::shared_ptr<PyramidPooling> psp;
  std::array<std::shared_ptr<UpsampleBlock>, 3> up;
  std::shared_ptr<Conv2d> final_conv;
  // Zhao head
  std::shared_ptr<ZhaoPyramidPooling> ppm;
  std::shared_ptr<ZhaoClassifier> cls, aux_cls;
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
