// `heatnet infer`: a checkpoint and an image pair in, a label mask, a colour mask and the
// logits out, equal to the library's own prediction; bad inputs give one line naming the file.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>

#include "heatnet/data/classes.hpp"
#include "heatnet/io/image.hpp"
#include "heatnet/io/npy.hpp"
#include "heatnet/nn/checkpoint.hpp"
#include "heatnet/nn/infer.hpp"
#include "heatnet/nn/presets.hpp"
#include "io/temp_dir.hpp"
#include "support/run_command.hpp"

using namespace heatnet;
using heatnet::test::run_command;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;
static const std::string kHeatnet = HEATNET_CLI;

namespace {

io::Image rgb_image(int w, int h, int bits = 8) {
  io::Image im = io::Image::make(w, h, 3, bits);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) {
        int v = (x * 37 + y * 11 + c * 80) % 256;
        if (bits == 8) im.at8(x, y, c) = uint8_t(v);
        else im.at16(x, y, c) = uint16_t(v * 257);
      }
  return im;
}

io::Image thermal_image(int w, int h) {
  io::Image im = io::Image::make(w, h, 1, 16);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) im.at16(x, y) = uint16_t(21500 + (x * 53 + y * 97) % 4000);
  return im;
}

// A tiny network whose checkpoint the command reads (random weights, running stats moved off
// their defaults by one train-mode forward).
fs::path make_checkpoint(const fs::path& dir, const std::string& arch, nn::Modality single = nn::Modality::Rgb) {
  nn::Init init;
  init.seed = 7;
  nn::SegmentationNet net(nn::segmentation_preset(arch, single), init);
  fs::path p = dir / (arch + ".safetensors");
  nn::save_checkpoint(net, p);
  return p;
}

}  // namespace

TEST_CASE("heatnet infer writes the mask, colours and logits the library predicts") {
  test::TempDir dir("infer");
  fs::path ckpt = make_checkpoint(dir.path, "heatnet-tiny");
  io::Image rgb = rgb_image(48, 32), thermal = thermal_image(48, 32);
  io::write_image(dir.path / "rgb.png", rgb);
  io::write_image(dir.path / "ir.png", thermal);
  std::string base = kHeatnet + " infer --checkpoint " + ckpt.string() + " --arch heatnet-tiny --rgb " +
                     (dir.path / "rgb.png").string() + " --thermal " + (dir.path / "ir.png").string();
  auto r = run_command(base + " --no-resize --out " + (dir.path / "mask.png").string() + " --color " +
                       (dir.path / "color.png").string() + " --logits " + (dir.path / "logits.npy").string());
  INFO(r.output);
  REQUIRE(r.status == 0);

  // The same prediction in-process.
  nn::Init init;
  nn::SegmentationNet net(nn::segmentation_preset("heatnet-tiny"), init);
  nn::load_weights(net, ckpt, "heatnet-tiny");
  nn::InferenceInput in = nn::prepare_inference(nn::Modality::RgbtLateFusion, &rgb, &thermal, false);
  nn::Prediction want = nn::predict(net, in.image, in.thermal);

  io::NpyArray logits = io::read_npy(dir.path / "logits.npy");
  CHECK(logits.type == io::NpyType::F4);
  CHECK(logits.shape == std::vector<int64_t>{1, 13, 32, 48});
  CHECK(io::npy_as<float>(logits, "logits.npy") == want.logits);
  io::Image mask = io::read_label_png(dir.path / "mask.png");
  REQUIRE(mask.width == 48);
  REQUIRE(mask.height == 32);
  CHECK(mask.u8 == want.labels);
  // argmax of the written logits, and the palette of each id.
  io::Image color = io::read_image(dir.path / "color.png", {3, 8, 48, 32});
  auto lv = io::npy_as<float>(logits, "logits.npy");
  size_t plane = 48 * 32;
  int distinct = 0;
  std::vector<bool> seen(13);
  for (size_t i = 0; i < plane; ++i) {
    int best = 0;
    for (int c = 1; c < 13; ++c)
      if (lv[size_t(c) * plane + i] > lv[size_t(best) * plane + i]) best = c;
    REQUIRE(mask.u8[i] == best);
    for (int k = 0; k < 3; ++k) REQUIRE(color.u8[3 * i + size_t(k)] == data::fr13_classes()[size_t(best)].rgb[size_t(k)]);
    if (!seen[size_t(best)]) seen[size_t(best)] = true, ++distinct;
  }
  CHECK(distinct >= 2);  // a constant mask would prove little

  // Default preprocessing: the authors' test window, 704x320, whatever the image size; a
  // 16-bit RGB image is accepted.
  io::write_image(dir.path / "rgb16.png", rgb_image(96, 33, 16));
  io::write_image(dir.path / "ir33.png", thermal_image(96, 33));
  auto d = run_command(kHeatnet + " infer --checkpoint " + ckpt.string() + " --arch heatnet-tiny --rgb " +
                       (dir.path / "rgb16.png").string() + " --thermal " + (dir.path / "ir33.png").string() + " --out " +
                       (dir.path / "mask2.png").string());
  INFO(d.output);
  REQUIRE(d.status == 0);
  io::Image mask2 = io::read_label_png(dir.path / "mask2.png");
  CHECK(mask2.width == 704);
  CHECK(mask2.height == 320);
}

TEST_CASE("heatnet infer runs one-modality networks (thermal-only PSPNet)") {
  test::TempDir dir("infer-thermal");
  fs::path ckpt = make_checkpoint(dir.path, "pspnet-tiny", nn::Modality::Thermal);
  io::write_image(dir.path / "ir.png", thermal_image(40, 24));
  auto r = run_command(kHeatnet + " infer --checkpoint " + ckpt.string() + " --arch pspnet-tiny --modality thermal --thermal " +
                       (dir.path / "ir.png").string() + " --no-resize --out " + (dir.path / "m.png").string());
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK(io::read_label_png(dir.path / "m.png").width == 40);
}

TEST_CASE("heatnet infer: bad inputs give one line naming the file and exit 2") {
  test::TempDir dir("infer-bad");
  fs::path ckpt = make_checkpoint(dir.path, "heatnet-tiny");
  fs::path other = make_checkpoint(dir.path, "pspnet-tiny");
  io::write_image(dir.path / "rgb.png", rgb_image(48, 32));
  io::write_image(dir.path / "ir.png", thermal_image(48, 32));
  io::write_image(dir.path / "ir_small.png", thermal_image(40, 32));
  io::write_image(dir.path / "rgb_odd.png", rgb_image(50, 32));
  io::write_image(dir.path / "ir_odd.png", thermal_image(50, 32));
  auto run = [&](const std::string& ck, const std::string& rgb, const std::string& ir, const std::string& extra = "") {
    std::string cmd = kHeatnet + " infer --checkpoint " + ck + " --arch heatnet-tiny --out " + (dir.path / "o.png").string();
    if (!rgb.empty()) cmd += " --rgb " + (dir.path / rgb).string();
    if (!ir.empty()) cmd += " --thermal " + (dir.path / ir).string();
    return run_command(cmd + " " + extra);
  };
  auto one_line = [](const test::CommandResult& r) { return std::count(r.output.begin(), r.output.end(), '\n') == 1; };

  auto missing = run(ckpt.string(), "nope.png", "ir.png", "--no-resize");
  CHECK(missing.status == 2);
  CHECK_THAT(missing.output, Contains("nope.png"));
  CHECK(one_line(missing));

  auto size = run(ckpt.string(), "rgb.png", "ir_small.png", "--no-resize");
  CHECK(size.status == 2);
  CHECK_THAT(size.output, Contains("ir_small.png") && Contains("40x32"));
  CHECK(one_line(size));

  auto arch = run(other.string(), "rgb.png", "ir.png", "--no-resize");
  CHECK(arch.status == 2);
  CHECK_THAT(arch.output, Contains(other.string()) && Contains("not a checkpoint of heatnet-tiny") &&
                              Contains("first 'feats.conv1_2.weight'"));
  CHECK(one_line(arch));

  auto no_file = run((dir.path / "none.safetensors").string(), "rgb.png", "ir.png");
  CHECK(no_file.status == 2);
  CHECK_THAT(no_file.output, Contains("none.safetensors"));

  auto odd = run(ckpt.string(), "rgb_odd.png", "ir_odd.png", "--no-resize");
  CHECK(odd.status == 2);
  CHECK_THAT(odd.output, Contains("rgb_odd.png") && Contains("multiple of 8"));

  auto no_thermal = run(ckpt.string(), "rgb.png", "");
  CHECK(no_thermal.status == 2);
  CHECK_THAT(no_thermal.output, Contains("--thermal"));
  CHECK(!fs::exists(dir.path / "o.png"));
  CHECK(run_command(kHeatnet + " infer --help").status == 0);
}
