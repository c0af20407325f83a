#include "heatnet/nn/presets.hpp"

#include "heatnet/error.hpp"

namespace heatnet::nn {
namespace {

bool starts_with(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }

// Narrow networks keep the full one's structure: bottleneck blocks, a downsample shortcut in
// every layer and identity shortcuts after it (layers 3 and 4 have two blocks), dilation at
// output stride 8, the four-bin pyramid and the three upsampling blocks.
SegmentationConfig narrow(int64_t width, int64_t bottleneck, std::vector<int64_t> up) {
  SegmentationConfig c;
  c.backbone.width = width;
  c.backbone.blocks = {1, 1, 2, 2};
  c.head.bottleneck = bottleneck;
  c.head.up = std::move(up);
  return c;
}

}  // namespace

std::vector<std::string> segmentation_preset_names() {
  return {"pspnet-r18",   "pspnet-r34",   "pspnet-r50",        "pspnet-r101",       "heatnet-r18",
          "heatnet-r34",  "heatnet-r50",  "heatnet-r101",      "heatnet-early-r18", "heatnet-early-r34",
          "heatnet-early-r50", "heatnet-early-r101", "pspnet-small", "heatnet-small", "pspnet-tiny",
          "heatnet-tiny", "pspnet-zhao-r18", "pspnet-zhao-r34", "pspnet-zhao-r50", "pspnet-zhao-r101",
          "pspnet-zhao-small", "pspnet-zhao-tiny"};
}

SegmentationConfig segmentation_preset(const std::string& name, Modality single, int64_t classes) {
  if (single != Modality::Rgb && single != Modality::Thermal)
    throw UsageError("preset " + name + ": a one-modality network is rgb or thermal");
  SegmentationConfig c;
  std::string family, size;
  Modality multi = Modality::RgbtLateFusion;
  bool zhao = starts_with(name, "pspnet-zhao-");
  if (zhao) family = "pspnet", size = name.substr(12);
  else if (starts_with(name, "pspnet-")) family = "pspnet", size = name.substr(7);
  else if (starts_with(name, "heatnet-early-")) family = "heatnet", size = name.substr(14), multi = Modality::RgbtEarlyFusion;
  else if (starts_with(name, "heatnet-")) family = "heatnet", size = name.substr(8);
  bool known = !family.empty();
  if (known) {
    if (size == "tiny") c = narrow(8, 32, {16, 8, 8});
    else if (size == "small") c = narrow(16, 128, {64, 32, 32});
    else if (size == "r18") c.backbone = ResNetConfig::resnet(18);
    else if (size == "r34") c.backbone = ResNetConfig::resnet(34);
    else if (size == "r50") c.backbone = ResNetConfig::resnet(50);
    else if (size == "r101") c.backbone = ResNetConfig::resnet(101);
    else known = false;
  }
  if (!known) {
    std::string list;
    for (const auto& n : segmentation_preset_names()) list += (list.empty() ? "" : ", ") + n;
    throw UsageError("unknown architecture preset '" + name + "' (known: " + list + ")");
  }
  c.modality = family == "pspnet" ? single : multi;
  if (zhao) {  // the paper's PSPNet: every block of layer3/4 dilated, its head and aux head
    c.backbone.convention = DilationConvention::AllBlocks;
    c.head = HeadConfig::zhao(c.backbone);
  }
  c.classes = classes;
  return c;
}

DiscriminatorConfig discriminator_preset(const std::string& segmentation_name, int64_t classes) {
  DiscriminatorConfig d;
  d.classes = classes;
  if (segmentation_name.find("tiny") != std::string::npos) d.ndf = 8;
  else if (segmentation_name.find("small") != std::string::npos) d.ndf = 16;
  return d;
}

}  // namespace heatnet::nn
