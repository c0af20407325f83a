#pragma once
// Named architectures for the command line and config files.
//   pspnet-r18|r34|r50|r101   one modality (rgb or thermal), the authors' PSP head
//   heatnet-r18|r34|r50|r101  the authors' late-fusion RGB-T student
//   heatnet-early-r50 ...     early fusion (4-channel stem), for comparison
//   pspnet-zhao-r18|...|tiny  the paper's PSPNet (Zhao et al.): every dilated block dilated,
//                             BN in the pyramid, 3x3 classifier, auxiliary head on layer3
//   pspnet-small / heatnet-small, pspnet-tiny / heatnet-tiny
//                             narrow and shallow networks that still run every code path
//                             (bottlenecks, both shortcuts, dilation, PSP, upsampling, dropout)
//                             for tests and the demo
//   fcdisc                    AdaptSegNet's output-space discriminator (see DiscriminatorConfig)
#include <string>
#include <vector>

#include "heatnet/nn/segmentation_net.hpp"

namespace heatnet::nn {

struct DiscriminatorConfig {
  int64_t classes = 13;
  int64_t ndf = 64;  // conv1 channels; AdaptSegNet's 64
};

// `single` is the modality of the one-modality presets (pspnet-*): Rgb or Thermal; the
// heatnet-* presets ignore it. Throws UsageError naming the preset and the known ones.
SegmentationConfig segmentation_preset(const std::string& name, Modality single = Modality::Rgb,
                                       int64_t classes = 13);
// The discriminator that goes with a segmentation preset: fcdisc at full width, narrower for
// the small and tiny presets.
DiscriminatorConfig discriminator_preset(const std::string& segmentation_name, int64_t classes = 13);
std::vector<std::string> segmentation_preset_names();

}  // namespace heatnet::nn
