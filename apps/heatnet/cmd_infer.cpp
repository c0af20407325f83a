// heatnet infer: segment one RGB / thermal / RGB-T image pair with a trained checkpoint.
#include <cstdio>
#include <filesystem>

#include "commands.hpp"
#include "heatnet/data/classes.hpp"
#include "heatnet/error.hpp"
#include "heatnet/gpu/device.hpp"
#include "heatnet/gpu/stream.hpp"
#include "heatnet/io/image.hpp"
#include "heatnet/io/npy.hpp"
#include "heatnet/nn/checkpoint.hpp"
#include "heatnet/nn/infer.hpp"
#include "heatnet/nn/presets.hpp"

namespace heatnet::cli {

namespace {

struct InferArgs {
  std::string checkpoint, arch, modality = "rgb", rgb, thermal, out, color, logits;
  bool no_resize = false;
};

void run_infer(const InferArgs& a) {
  nn::Modality single = a.modality == "thermal" ? nn::Modality::Thermal : nn::Modality::Rgb;
  nn::SegmentationConfig cfg = nn::segmentation_preset(a.arch, single);
  bool wants_rgb = cfg.modality != nn::Modality::Thermal, wants_thermal = cfg.modality != nn::Modality::Rgb;
  if (wants_rgb && a.rgb.empty()) throw UsageError(a.arch + " (" + nn::modality_name(cfg.modality) + ") needs --rgb");
  if (wants_thermal && a.thermal.empty())
    throw UsageError(a.arch + " (" + nn::modality_name(cfg.modality) + ") needs --thermal");
  // Read every input before the (slow) network is built, so a bad file fails at once.
  if (!std::filesystem::exists(a.checkpoint)) throw InputError(a.checkpoint + ": no such checkpoint file");
  io::Image rgb, thermal;
  if (wants_rgb) rgb = io::read_image(a.rgb);
  if (wants_thermal) thermal = io::read_image(a.thermal);
  nn::InferenceInput in = nn::prepare_inference(cfg.modality, wants_rgb ? &rgb : nullptr, wants_thermal ? &thermal : nullptr,
                                                !a.no_resize, a.rgb, a.thermal);
  nn::Init init;
  nn::SegmentationNet net(cfg, init);
  nn::load_weights(net, a.checkpoint, a.arch);
  nn::Prediction p = nn::predict(net, in.image, in.thermal);

  int w = int(p.width), h = int(p.height);
  io::Image mask = io::Image::make(w, h, 1, 8);
  mask.u8 = p.labels;
  io::write_image(a.out, mask);
  if (!a.color.empty()) {
    const auto& classes = data::fr13_classes();
    io::Image color = io::Image::make(w, h, 3, 8);
    for (size_t i = 0; i < p.labels.size(); ++i)
      for (int c = 0; c < 3; ++c)
        color.u8[3 * i + size_t(c)] = p.labels[i] < classes.size() ? classes[p.labels[i]].rgb[size_t(c)] : uint8_t(255);
    io::write_image(a.color, color);
  }
  if (!a.logits.empty()) io::write_npy<float>(a.logits, {1, p.classes, p.height, p.width}, p.logits.data());
  std::printf("infer %s: %dx%d, %lld classes -> %s\n", a.arch.c_str(), w, h, (long long)p.classes, a.out.c_str());
}

}  // namespace

void add_infer_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("infer", "Segment one image (pair) with a trained checkpoint");
  cmd->footer(
      "Preprocessing (default) is the authors' test pipeline: resize to 960x320, keep columns [148, 852),\n"
      "so outputs are 704x320; --no-resize runs at the image's own size (sides multiples of 8).\n"
      "RGB: 8- or 16-bit PNG. Thermal: 16-bit raw counts (clipped to [21800, 25000] and scaled, as the\n"
      "authors do) or 8-bit (v / 255), aligned with the RGB image (same size).\n"
      "Outputs: MASK.png 8-bit class ids, COLOR.png the class palette, LOGITS.npy float32 (1, classes, H, W).");
  auto a = std::make_shared<InferArgs>();
  cmd->add_option("--checkpoint", a->checkpoint, "safetensors checkpoint (heatnet's or converted from PyTorch)")
      ->required()->type_name("FILE");
  cmd->add_option("--arch", a->arch, "architecture preset (heatnet-r50, pspnet-r50, heatnet-tiny, ...)")
      ->required()->type_name("PRESET");
  cmd->add_option("--modality", a->modality, "modality of a one-modality preset (pspnet-*): rgb | thermal")
      ->check(CLI::IsMember({"rgb", "thermal"}));
  cmd->add_option("--rgb", a->rgb, "RGB image")->type_name("IMG");
  cmd->add_option("--thermal", a->thermal, "thermal image")->type_name("IMG");
  cmd->add_option("--out", a->out, "label mask (8-bit PNG of class ids)")->required()->type_name("MASK.png");
  cmd->add_option("--color", a->color, "colour-coded mask")->type_name("COLOR.png");
  cmd->add_option("--logits", a->logits, "logits as .npy")->type_name("LOGITS.npy");
  cmd->add_flag("--no-resize", a->no_resize, "run at the image's own size (no preprocessing)");
  cmd->callback([a] { run_infer(*a); });
}

}  // namespace heatnet::cli
