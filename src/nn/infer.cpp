#include "heatnet/nn/infer.hpp"

#include <algorithm>

#include "heatnet/autograd/var.hpp"
#include "heatnet/error.hpp"
#include "heatnet/io/safetensors.hpp"
#include "heatnet/nn/checkpoint.hpp"
#include "heatnet/ops/argmax.hpp"

namespace heatnet::nn {
namespace {

// 8-bit, 3-channel RGB for the preprocessing (16-bit scaled to 0..255, alpha dropped).
io::Image rgb8(const io::Image& in, const std::string& name) {
  if (in.channels != 3 && in.channels != 4)
    throw InputError(name + ": an RGB image has 3 channels, this one " + std::to_string(in.channels));
  io::Image out = io::Image::make(in.width, in.height, 3, 8);
  for (int y = 0; y < in.height; ++y)
    for (int x = 0; x < in.width; ++x)
      for (int c = 0; c < 3; ++c)
        out.at8(x, y, c) = in.bits == 16 ? uint8_t((uint32_t(in.at16(x, y, c)) * 255 + 32767) / 65535) : in.at8(x, y, c);
  return out;
}

// 16-bit raw counts; 8-bit thermal maps onto the authors' clip range so that it normalises to
// v / 255 (then to [-1, 1]).
io::Image thermal16(const io::Image& in, const std::string& name) {
  if (in.channels != 1)
    throw InputError(name + ": a thermal image has 1 channel, this one " + std::to_string(in.channels));
  if (in.bits == 16) return in;
  io::Image out = io::Image::make(in.width, in.height, 1, 16);
  for (size_t i = 0; i < in.u8.size(); ++i)
    out.u16[i] = uint16_t(data::kThermalMin + (data::kThermalMax - data::kThermalMin) * in.u8[i] / 255.0 + 0.5);
  return out;
}

}  // namespace

InferenceInput prepare_inference(Modality modality, const io::Image* rgb, const io::Image* thermal, bool resize,
                                 const std::string& rgb_name, const std::string& thermal_name,
                                 const data::PreprocessConfig& preprocess) {
  bool wants_rgb = modality != Modality::Thermal, wants_thermal = modality != Modality::Rgb;
  if (wants_rgb && !rgb) throw UsageError(std::string("a ") + modality_name(modality) + " network needs an RGB image");
  if (wants_thermal && !thermal)
    throw UsageError(std::string("a ") + modality_name(modality) + " network needs a thermal image");
  data::RgbtFrame f;
  if (wants_rgb) f.rgb = rgb8(*rgb, rgb_name);
  if (wants_thermal) f.thermal = thermal16(*thermal, thermal_name);
  if (wants_rgb && wants_thermal && (f.rgb.width != f.thermal.width || f.rgb.height != f.thermal.height))
    throw InputError(thermal_name + ": thermal image is " + std::to_string(f.thermal.width) + "x" +
                     std::to_string(f.thermal.height) + ", the RGB image " + rgb_name + " is " +
                     std::to_string(f.rgb.width) + "x" + std::to_string(f.rgb.height) + " (they must be aligned)");
  // The preprocessing works on pairs: fill the modality the network does not read.
  const io::Image& ref = wants_rgb ? f.rgb : f.thermal;
  if (!wants_rgb) f.rgb = io::Image::make(ref.width, ref.height, 3, 8);
  if (!wants_thermal) f.thermal = io::Image::make(ref.width, ref.height, 1, 16);
  if (!resize && (ref.width % 8 || ref.height % 8))
    throw InputError((wants_rgb ? rgb_name : thermal_name) + ": " + std::to_string(ref.width) + "x" +
                     std::to_string(ref.height) + " is not a multiple of 8 (the network's output stride); "
                     "crop it or use the default preprocessing");
  data::PreprocessConfig c = preprocess;
  if (!resize) {
    c.resize_width = ref.width, c.resize_height = ref.height;
    c.test_columns = {0, 0, ref.width, ref.height};
  }
  data::Prepared p = data::prepare_test(f, c);
  InferenceInput in;
  in.width = p.width, in.height = p.height;
  Tensor rgb_t = Tensor::from<float>({1, 3, p.height, p.width}, p.rgb);
  Tensor th_t = Tensor::from<float>({1, 1, p.height, p.width}, p.thermal);
  switch (modality) {
    case Modality::Rgb: in.image = rgb_t; break;
    case Modality::Thermal: in.image = th_t; break;
    default: in.image = rgb_t, in.thermal = th_t; break;
  }
  return in;
}

Prediction predict(SegmentationNet& net, const Tensor& image, const Tensor& thermal, const PredictOptions& options) {
  const bool was_training = net.training();
  net.train(options.training_mode);
  Prediction p;
  ops::ArgmaxResult am;
  {
    autograd::NoGrad no_grad;
    autograd::Var out = net.forward(autograd::Var(image), thermal.defined() ? autograd::Var(thermal) : autograd::Var());
    const Shape& s = out.shape();
    p.batch = s[0], p.classes = s[1], p.height = s[2], p.width = s[3];
    if (options.logits) p.logits = out.value().to_vector<float>();
    am = ops::argmax_confidence(out.value());
  }
  net.train(was_training);
  const auto labels = am.labels.to_vector<int32_t>();
  p.labels.resize(labels.size());
  std::transform(labels.begin(), labels.end(), p.labels.begin(), [](int32_t l) { return uint8_t(std::min(l, 255)); });
  p.confidence = am.confidence.to_vector<float>();
  return p;
}

}  // namespace heatnet::nn
