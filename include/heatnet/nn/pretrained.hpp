#pragma once
// ImageNet initialisation of a segmentation network's encoder from torchvision ResNet weights
// (a safetensors file, e.g. resnet50-*.pth converted by tools/convert_checkpoint.py; fc is
// ignored). Where the network differs from torchvision's ResNet:
//   thermal stem (conv1_2, or conv1 of a thermal-only network): the channel mean of conv1
//   early fusion's 4-channel conv1: the RGB filters plus their channel mean as the fourth
//   late fusion's bn1_2, layer1_2, layer2_2: copies of bn1, layer1, layer2
//   late fusion's layer3.0.conv1 (both layer2 outputs, twice the channels): torchvision's
//     filters halved on each half, so equal RGB and thermal features give torchvision's output;
//     torchvision's layer3.0.downsample has no counterpart (the shortcut is the identity).
// The head is left as initialised.
#include <filesystem>
#include <string>
#include <vector>

#include "heatnet/nn/segmentation_net.hpp"

namespace heatnet::nn {

struct PretrainedReport {
  std::vector<std::string> copied;    // our names filled from the same torchvision tensor
  std::vector<std::string> derived;   // filled from a mean, a copy of another branch or a split
  std::vector<std::string> unused;    // file entries nothing was taken from (fc, layer3.0.downsample)
};

// Throws InputError naming the file and the first torchvision key that is missing or shaped
// unlike the network's (e.g. a ResNet-18 file for a ResNet-50 network).
PretrainedReport load_imagenet_backbone(SegmentationNet& net, const std::filesystem::path& torchvision_file);

}  // namespace heatnet::nn
