// The networks are the authors' networks, parameter for parameter: every name and shape of
// the reference state dicts, and the published learnable-parameter counts.
#include <catch2/catch.hpp>

#include <fstream>
#include <map>
#include <sstream>

#include "heatnet/nn/presets.hpp"
#include "heatnet/nn/segmentation_net.hpp"

using namespace heatnet;
using namespace heatnet::nn;

namespace {

// "name [d0, d1, ...]" lines of a reference listing whose names start with `prefix`.
std::map<std::string, Shape> reference(const std::string& file, const std::string& prefix) {
  std::ifstream in(std::string(HEATNET_SHARED_DIR) + "/reference/" + file);
  REQUIRE(in.good());
  std::map<std::string, Shape> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind(prefix, 0) != 0) continue;
    std::string name = line.substr(prefix.size(), line.find(' ') - prefix.size());
    Shape shape;
    std::string dims = line.substr(line.find('[') + 1);
    std::stringstream ss(dims);
    int64_t d;
    char sep;
    while (ss >> d) {
      shape.push_back(d);
      ss >> sep;
    }
    out[name] = shape;
  }
  return out;
}

std::map<std::string, Shape> ours(Module& m) {
  std::map<std::string, Shape> out;
  for (const auto& [name, t] : m.state_dict()) out[name] = t.shape();
  return out;
}

}  // namespace

TEST_CASE("heatnet-r50 has every name and shape of the authors' late-fusion network") {
  Init init;
  SegmentationConfig c;  // defaults: ResNet-50, output stride 8, late fusion, 13 classes
  SegmentationNet net(c, init);
  auto want = reference("heatnet_reference_state_dict.txt", "trgb_segnet.");
  auto have = ours(net);
  for (const auto& [name, shape] : want) {
    INFO(name);
    REQUIRE(have.count(name));
    CHECK(have[name] == shape);
  }
  CHECK(have.size() == want.size());
  CHECK(net.learnable_parameter_count() == 54361040);
}

TEST_CASE("fcdisc on 13 classes matches AdaptSegNet's discriminator") {
  Init init;
  FCDiscriminator d(13, init);
  auto want = reference("heatnet_reference_state_dict.txt", "critics.0.");
  CHECK(ours(d) == want);
  CHECK(d.learnable_parameter_count() == 2774977);
}

TEST_CASE("the ResNet-50 backbone carries torchvision's names (without fc)") {
  Init init;
  ResNet r(ResNetConfig::resnet(50), 3, init);
  auto want = reference("resnet50_torchvision_state_dict.txt", "");
  want.erase("fc.weight");
  want.erase("fc.bias");
  CHECK(ours(r) == want);
}

TEST_CASE("output stride and the two dilation conventions") {
  ResNetConfig c = ResNetConfig::resnet(50);
  c.output_stride = 8;
  CHECK(c.stride(2) == 1);
  CHECK(c.stride(3) == 1);
  CHECK(c.dilation(2, 0) == 1);  // the authors' block 0
  CHECK(c.dilation(2, 1) == 2);
  CHECK(c.dilation(3, 2) == 4);
  c.convention = DilationConvention::AllBlocks;
  CHECK(c.dilation(3, 0) == 4);
  c.output_stride = 16;
  CHECK(c.stride(2) == 2);
  CHECK(c.dilation(3, 1) == 2);
  c.output_stride = 32;
  CHECK(c.stride(3) == 2);
  CHECK(c.dilation(3, 1) == 1);
}

TEST_CASE("presets name the authors' networks and the small ones") {
  using namespace heatnet::nn;
  CHECK(segmentation_preset("heatnet-r50").modality == Modality::RgbtLateFusion);
  CHECK(segmentation_preset("heatnet-early-r18").modality == Modality::RgbtEarlyFusion);
  CHECK(segmentation_preset("pspnet-r50", Modality::Thermal).modality == Modality::Thermal);
  CHECK(segmentation_preset("pspnet-r34").backbone.block == BlockKind::Basic);
  CHECK(segmentation_preset("heatnet-tiny", Modality::Rgb, 5).classes == 5);
  CHECK(discriminator_preset("heatnet-r50").ndf == 64);
  CHECK(discriminator_preset("heatnet-tiny").ndf == 8);
  for (const auto& name : segmentation_preset_names()) CHECK_NOTHROW(segmentation_preset(name));
  CHECK_THROWS_WITH(segmentation_preset("heatnet-r51"), Catch::Contains("unknown architecture preset 'heatnet-r51'"));
}

TEST_CASE("pspnet-zhao-r50 has the paper's head: BN pyramid to 512, 3x3 classifier, aux on layer3, all blocks dilated") {
  SegmentationConfig c = segmentation_preset("pspnet-zhao-r50");
  CHECK(c.head.kind == HeadKind::Zhao);
  CHECK(c.backbone.convention == DilationConvention::AllBlocks);
  CHECK(c.backbone.dilation(2, 0) == 2);
  CHECK(c.backbone.dilation(3, 0) == 4);
  Init init;
  SegmentationNet net(c, init);
  auto have = ours(net);
  for (int i = 0; i < 4; ++i) {
    CHECK(have["ppm.features." + std::to_string(i) + ".1.weight"] == Shape{512, 2048, 1, 1});
    CHECK(have["ppm.features." + std::to_string(i) + ".2.running_var"] == Shape{512});
  }
  CHECK(have["cls.0.weight"] == Shape{512, 4096, 3, 3});
  CHECK(have["cls.1.weight"] == Shape{512});
  CHECK(have["cls.4.weight"] == Shape{13, 512, 1, 1});
  CHECK(have["cls.4.bias"] == Shape{13});
  CHECK(have["aux.0.weight"] == Shape{256, 1024, 3, 3});
  CHECK(have["aux.4.weight"] == Shape{13, 256, 1, 1});
  CHECK(have.count("psp.bottleneck.weight") == 0);
  CHECK(have.count("cls.0.bias") == 0);
  CHECK(net.late == nullptr);
  // The paper's loss weight for the auxiliary head.
  CHECK(c.head.aux_weight == 0.4f);
}
