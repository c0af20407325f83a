// Initialisation: the authors' N(0, 0.02) scheme, and ImageNet weights from a torchvision-named
// ResNet file (here a narrow ResNet written by heatnet itself, plus an fc, with torchvision's
// names) mapped onto late-fusion, early-fusion and thermal-only encoders.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "heatnet/io/safetensors.hpp"
#include "heatnet/nn/checkpoint.hpp"
#include "heatnet/nn/presets.hpp"
#include "heatnet/nn/pretrained.hpp"
#include "io/temp_dir.hpp"

using namespace heatnet;
using namespace heatnet::nn;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

struct Stats {
  double mean = 0, std = 0;
  size_t n = 0;
};

Stats stats(const std::vector<float>& v) {
  Stats s;
  s.n = v.size();
  for (float x : v) s.mean += x;
  s.mean /= double(s.n);
  for (float x : v) s.std += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(s.std / double(s.n));
  return s;
}

std::vector<float> values(Module& m, const std::string& name) { return m.state_dict().at(name).to_vector<float>(); }

// torchvision's names for the tiny presets' backbone, with an fc as torchvision files have.
fs::path torchvision_like(const fs::path& dir) {
  Init init;
  init.seed = 11;
  init.conv_std = 0.1f;
  init.bn_std = 0.3f;
  ResNet r(segmentation_preset("heatnet-tiny").backbone, 3, init);
  fs::path p = dir / "resnet.safetensors";
  save_checkpoint(r, p);
  io::SafetensorsFile f = io::read_safetensors(p);
  f.tensors["fc.weight"] = io::StoredTensor::from_float({10, 256}, std::vector<float>(2560, 0.5f));
  f.tensors["fc.bias"] = io::StoredTensor::from_float({10}, std::vector<float>(10, 0.5f));
  io::write_safetensors(p, f);
  return p;
}

}  // namespace

TEST_CASE("the authors' initialisation: conv N(0, 0.02), BN weight N(1, 0.02), biases 0") {
  Init init;
  SegmentationNet net(segmentation_preset("heatnet-small"), init);
  std::vector<float> conv, bn_w, zeros, prelu;
  for (auto& [name, p] : net.named_parameters()) {
    auto v = p->value().to_vector<float>();
    bool bn = net.state_dict().count(name.substr(0, name.rfind('.')) + ".running_mean") > 0;
    if (p->value().rank() == 4) conv.insert(conv.end(), v.begin(), v.end());
    else if (bn && name.ends_with(".weight")) bn_w.insert(bn_w.end(), v.begin(), v.end());
    else if (name.ends_with(".bias")) zeros.insert(zeros.end(), v.begin(), v.end());
    else prelu.insert(prelu.end(), v.begin(), v.end());
  }
  Stats c = stats(conv), b = stats(bn_w);
  INFO("conv " << c.n << " mean " << c.mean << " std " << c.std << "; bn " << b.n << " mean " << b.mean << " std " << b.std);
  REQUIRE(c.n > 100000);
  CHECK(std::abs(c.mean) < 2e-4);
  CHECK(std::abs(c.std - 0.02) < 2e-4);
  CHECK(std::abs(b.mean - 1) < 3e-3);
  CHECK(std::abs(b.std - 0.02) < 3e-3);
  for (float z : zeros) REQUIRE(z == 0.0f);
  CHECK(prelu.size() == 3);
  for (float p : prelu) CHECK(p == 0.25f);  // PyTorch's PReLU default
  // Seeded: the same seed gives the same network, another seed another one.
  Init same, other;
  other.seed = 2;
  SegmentationNet a(segmentation_preset("heatnet-tiny"), same), b2(segmentation_preset("heatnet-tiny"), other);
  Init again;
  SegmentationNet a2(segmentation_preset("heatnet-tiny"), again);
  CHECK(values(a, "psp.bottleneck.weight") == values(a2, "psp.bottleneck.weight"));
  CHECK(values(a, "psp.bottleneck.weight") != values(b2, "psp.bottleneck.weight"));
}

TEST_CASE("ImageNet weights initialise the late-fusion encoder: thermal stem from the channel mean") {
  test::TempDir dir("imagenet");
  fs::path file = torchvision_like(dir.path);
  io::SafetensorsFile tv = io::read_safetensors(file);
  Init init;
  SegmentationNet net(segmentation_preset("heatnet-tiny"), init);
  auto head_before = values(net, "psp.bottleneck.weight");
  PretrainedReport r = load_imagenet_backbone(net, file);
  CHECK(values(net, "feats.layer1.0.conv2.weight") == tv.tensors.at("layer1.0.conv2.weight").to_float());
  CHECK(values(net, "feats.layer1_2.0.conv2.weight") == tv.tensors.at("layer1.0.conv2.weight").to_float());
  CHECK(values(net, "feats.layer2_2.0.bn1.running_var") == tv.tensors.at("layer2.0.bn1.running_var").to_float());
  CHECK(values(net, "feats.bn1_2.weight") == tv.tensors.at("bn1.weight").to_float());
  CHECK(values(net, "feats.layer4.1.conv3.weight") == tv.tensors.at("layer4.1.conv3.weight").to_float());
  // conv1_2[o, 0] = mean_c conv1[o, c]
  auto rgb = tv.tensors.at("conv1.weight").to_float();
  auto th = values(net, "feats.conv1_2.weight");
  REQUIRE(th.size() == rgb.size() / 3);
  for (size_t o = 0; o < 8; ++o)
    for (size_t j = 0; j < 49; ++j)
      REQUIRE(th[o * 49 + j] == Approx((rgb[(o * 3) * 49 + j] + rgb[(o * 3 + 1) * 49 + j] + rgb[(o * 3 + 2) * 49 + j]) / 3).epsilon(1e-5).margin(1e-7));
  // layer3.0.conv1 reads both layer2 outputs: torchvision's filters halved on each half.
  auto l3 = values(net, "feats.layer3.0.conv1.weight");
  auto l3tv = tv.tensors.at("layer3.0.conv1.weight").to_float();
  REQUIRE(l3.size() == 2 * l3tv.size());
  CHECK(l3[0] == 0.5f * l3tv[0]);
  CHECK(l3[64] == 0.5f * l3tv[0]);  // input channel 64 = the thermal copy of channel 0
  CHECK(values(net, "psp.bottleneck.weight") == head_before);
  auto has = [](const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); };
  CHECK(has(r.unused, "fc.weight"));
  CHECK(has(r.unused, "layer3.0.downsample.0.weight"));
  CHECK(has(r.derived, "feats.conv1_2.weight"));
  CHECK(has(r.copied, "feats.layer4.1.bn3.bias"));
  CHECK(r.unused.size() == 2 + 6);  // fc.{weight,bias}, layer3.0.downsample.{0.weight, 1.*5}
}

TEST_CASE("ImageNet weights for early fusion and thermal-only stems, and a wrong file named") {
  test::TempDir dir("imagenet2");
  fs::path file = torchvision_like(dir.path);
  auto rgb = io::read_safetensors(file).tensors.at("conv1.weight").to_float();
  Init init;
  SegmentationNet early(segmentation_preset("heatnet-early-tiny"), init);
  load_imagenet_backbone(early, file);
  auto e = values(early, "feats.conv1.weight");
  REQUIRE(e.size() == 8 * 4 * 49);
  CHECK(e[0] == rgb[0]);
  CHECK(e[2 * 49 + 5] == rgb[2 * 49 + 5]);
  CHECK(e[3 * 49] == Approx((rgb[0] + rgb[49] + rgb[98]) / 3).epsilon(1e-5).margin(1e-7));
  SegmentationNet thermal(segmentation_preset("pspnet-tiny", Modality::Thermal), init);
  load_imagenet_backbone(thermal, file);
  CHECK(values(thermal, "feats.conv1.weight")[0] == Approx((rgb[0] + rgb[49] + rgb[98]) / 3).epsilon(1e-5).margin(1e-7));
  SegmentationNet wide(segmentation_preset("pspnet-small"), init);
  CHECK_THROWS_WITH(load_imagenet_backbone(wide, file), Contains(file.string()) && Contains("'bn1.bias' is [8]"));
}
