#include "heatnet/nn/segmentation_net.hpp"

#include "heatnet/autograd/nn_functions.hpp"
#include "heatnet/error.hpp"

namespace heatnet::nn {

const char* modality_name(Modality m) {
  switch (m) {
    case Modality::Rgb: return "rgb";
    case Modality::Thermal: return "thermal";
    case Modality::RgbtLateFusion: return "rgbt-late";
    case Modality::RgbtEarlyFusion: return "rgbt-early";
  }
  return "?";
}

int64_t modality_channels(Modality m) {
  switch (m) {
    case Modality::Rgb: return 3;
    case Modality::Thermal: return 1;
    case Modality::RgbtLateFusion: return 4;
    case Modality::RgbtEarlyFusion: return 4;
  }
  return 0;
}

static Conv2dOptions conv(int64_t in, int64_t out, int64_t k, bool bias, int64_t stride = 1, int64_t padding = -1) {
  Conv2dOptions o;
  o.in = in, o.out = out, o.kernel = k, o.stride = stride, o.bias = bias;
  o.padding = padding >= 0 ? padding : k / 2;
  return o;
}

LateFusionEncoder::LateFusionEncoder(const ResNetConfig& c, Init& init) : config(c) {
  Stem rgb = make_stem(3, c.width, init), thermal = make_stem(1, c.width, init);
  conv1 = register_module("conv1", rgb.conv);
  bn1 = register_module("bn1", rgb.bn);
  conv1_2 = register_module("conv1_2", thermal.conv);
  bn1_2 = register_module("bn1_2", thermal.bn);
  layer1 = register_module("layer1", std::make_shared<ResNetLayer>(c, 0, c.width, init));
  layer1_2 = register_module("layer1_2", std::make_shared<ResNetLayer>(c, 0, c.width, init));
  layer2 = register_module("layer2", std::make_shared<ResNetLayer>(c, 1, c.out_channels(0), init));
  layer2_2 = register_module("layer2_2", std::make_shared<ResNetLayer>(c, 1, c.out_channels(0), init));
  layer3 = register_module("layer3", std::make_shared<ResNetLayer>(c, 2, 2 * c.out_channels(1), init));
  layer4 = register_module("layer4", std::make_shared<ResNetLayer>(c, 3, c.out_channels(2), init));
}

PyramidPooling::PyramidPooling(int64_t in, const HeadConfig& h, Init& init) : bins(h.bins) {
  auto stages = register_module("stages", std::make_shared<Module>());
  for (size_t i = 0; i < bins.size(); ++i) {
    // stages.i.0 is the parameter-free pool; only stages.i.1 (the conv) holds weights.
    auto stage = std::make_shared<Sequential>();
    stage->add(std::make_shared<Module>());
    stage_convs.push_back(stage->add(std::make_shared<Conv2d>(conv(in, in, 1, false), init)));
    stages->add_module(std::to_string(i), stage);
  }
  bottleneck = register_module("bottleneck",
                               std::make_shared<Conv2d>(conv(in * static_cast<int64_t>(bins.size() + 1), h.bottleneck, 1, true), init));
}

UpsampleBlock::UpsampleBlock(int64_t in, int64_t out, Init& init) {
  auto seq = register_module("conv", std::make_shared<Sequential>());
  conv3x3 = seq->add(std::make_shared<Conv2d>(conv(in, out, 3, true), init));
  bn = seq->add(std::make_shared<BatchNorm2d>(out, init));
  prelu = seq->add(std::make_shared<PReLU>(1));
}

HeadConfig HeadConfig::zhao(const ResNetConfig& backbone) {
  HeadConfig h;
  h.kind = HeadKind::Zhao;
  h.reduction = backbone.out_channels(3) / static_cast<int64_t>(h.bins.size());
  h.classifier = backbone.out_channels(3) / 4;
  h.aux = backbone.out_channels(2) / 4;
  return h;
}

ZhaoPyramidPooling::ZhaoPyramidPooling(int64_t in, const HeadConfig& h, Init& init) : bins(h.bins) {
  auto features = register_module("features", std::make_shared<Module>());
  for (size_t i = 0; i < bins.size(); ++i) {
    auto branch = std::make_shared<Sequential>();
    branch->add(std::make_shared<Module>());  // AdaptiveAvgPool2d
    convs.push_back(branch->add(std::make_shared<Conv2d>(conv(in, h.reduction, 1, false), init)));
    bns.push_back(branch->add(std::make_shared<BatchNorm2d>(h.reduction, init)));
    branch->add(std::make_shared<Module>());  // ReLU
    features->add_module(std::to_string(i), branch);
  }
}

ZhaoClassifier::ZhaoClassifier(int64_t in, int64_t hidden, int64_t classes, Init& init) {
  conv3x3 = register_module("0", std::make_shared<Conv2d>(conv(in, hidden, 3, false), init));
  bn = register_module("1", std::make_shared<BatchNorm2d>(hidden, init));
  register_module("2", std::make_shared<Module>());  // ReLU
  register_module("3", std::make_shared<Module>());  // Dropout2d
  conv1x1 = register_module("4", std::make_shared<Conv2d>(conv(hidden, classes, 1, true), init));
}

SegmentationNet::SegmentationNet(const SegmentationConfig& c, Init& init) : config(c) {
  if (c.modality == Modality::RgbtLateFusion) late = register_module("feats", std::make_shared<LateFusionEncoder>(c.backbone, init));
  else resnet = register_module("feats", std::make_shared<ResNet>(c.backbone, modality_channels(c.modality), init));
  int64_t features = c.backbone.out_channels(3);
  if (c.head.kind == HeadKind::Zhao) {
    ppm = register_module("ppm", std::make_shared<ZhaoPyramidPooling>(features, c.head, init));
    int64_t concat = features + c.head.reduction * static_cast<int64_t>(c.head.bins.size());
    cls = register_module("cls", std::make_shared<ZhaoClassifier>(concat, c.head.classifier, c.classes, init));
    aux_cls = register_module("aux", std::make_shared<ZhaoClassifier>(c.backbone.out_channels(2), c.head.aux, c.classes, init));
    return;
  }
  psp = register_module("psp", std::make_shared<PyramidPooling>(features, c.head, init));
  int64_t in = c.head.bottleneck;
  for (int i = 0; i < 3; ++i) {
    up[static_cast<size_t>(i)] = register_module("up_" + std::to_string(i + 1),
                                                 std::make_shared<UpsampleBlock>(in, c.head.up[static_cast<size_t>(i)], init));
    in = c.head.up[static_cast<size_t>(i)];
  }
  auto final_seq = register_module("final", std::make_shared<Sequential>());
  final_conv = final_seq->add(std::make_shared<Conv2d>(conv(in, c.classes, 1, true), init));
}

FCDiscriminator::FCDiscriminator(int64_t classes, Init& init, int64_t ndf) {
  const int64_t channels[] = {classes, ndf, ndf * 2, ndf * 4, ndf * 8, 1};
  const char* names[] = {"conv1", "conv2", "conv3", "conv4", "classifier"};
  for (int i = 0; i < 5; ++i)
    convs[static_cast<size_t>(i)] =
        register_module(names[i], std::make_shared<Conv2d>(conv(channels[i], channels[i + 1], 4, true, 2, 1), init));
}

using autograd::Var;

Var LateFusionEncoder::forward(const Var& rgb, const Var& thermal, Var* layer3_out) {
  Var a = layer2->forward(layer1->forward(stem_forward(*conv1, *bn1, rgb)));
  Var b = layer2_2->forward(layer1_2->forward(stem_forward(*conv1_2, *bn1_2, thermal)));
  Var l3 = layer3->forward(autograd::channel_concat({a, b}));
  if (layer3_out) *layer3_out = l3;
  return layer4->forward(l3);
}

Var ZhaoPyramidPooling::forward(const Var& x) {
  int64_t h = x.shape()[2], w = x.shape()[3];
  std::vector<Var> parts{x};
  for (size_t i = 0; i < bins.size(); ++i) {
    Var p = autograd::relu(bns[i]->forward(convs[i]->forward(autograd::adaptive_avg_pool2d(x, bins[i], bins[i]))));
    parts.push_back(autograd::resize_bilinear(p, h, w, true));
  }
  return autograd::channel_concat(parts);
}

Var ZhaoClassifier::forward(const Var& x, float dropout, uint64_t seed) {
  Var y = autograd::relu(bn->forward(conv3x3->forward(x)));
  return conv1x1->forward(autograd::dropout2d(y, dropout, seed, training()));
}

Var PyramidPooling::forward(const Var& x) {
  int64_t h = x.shape()[2], w = x.shape()[3];
  std::vector<Var> parts;
  for (size_t i = 0; i < bins.size(); ++i) {
    Var p = stage_convs[i]->forward(autograd::adaptive_avg_pool2d(x, bins[i], bins[i]));
    parts.push_back(autograd::resize_bilinear(p, h, w, false));
  }
  parts.push_back(x);
  return autograd::relu(bottleneck->forward(autograd::channel_concat(parts)));
}

Var UpsampleBlock::forward(const Var& x) {
  Var up = autograd::resize_bilinear(x, 2 * x.shape()[2], 2 * x.shape()[3], false);
  return prelu->forward(bn->forward(conv3x3->forward(up)));
}

Var SegmentationNet::forward(const Var& image, const Var& thermal, Var* aux) {
  Var f, l3;
  bool zhao = config.head.kind == HeadKind::Zhao;
  Var* l3_out = zhao && aux ? &l3 : nullptr;
  if (late) {
    if (!thermal.defined()) throw Error("SegmentationNet: an RGB-T network needs a thermal image");
    f = late->forward(image, thermal, l3_out);
  } else if (config.modality == Modality::RgbtEarlyFusion) {
    if (!thermal.defined()) throw Error("SegmentationNet: an RGB-T network needs a thermal image");
    f = resnet->forward(autograd::channel_concat({image, thermal}), l3_out);
  } else {
    f = resnet->forward(image, l3_out);
  }
  bool train = training();
  if (zhao) {
    int64_t h = image.shape()[2], w = image.shape()[3];
    float p = config.head.dropout_classifier;
    if (aux) *aux = autograd::resize_bilinear(aux_cls->forward(l3, p, dropout_seed++), h, w, true);
    return autograd::resize_bilinear(cls->forward(ppm->forward(f), p, dropout_seed++), h, w, true);
  }
  Var p = autograd::dropout2d(psp->forward(f), config.head.dropout_bottleneck, dropout_seed++, train);
  for (auto& u : up) p = autograd::dropout2d(u->forward(p), config.head.dropout_up, dropout_seed++, train);
  return final_conv->forward(p);
}

Var FCDiscriminator::forward(const Var& x, bool upsample_to_input) {
  Var y = x;
  for (size_t i = 0; i < 4; ++i) y = autograd::leaky_relu(convs[i]->forward(y), 0.2f);
  y = convs[4]->forward(y);
  if (upsample_to_input) y = autograd::resize_bilinear(y, x.shape()[2], x.shape()[3], false);
  return y;
}

}  // namespace heatnet::nn
