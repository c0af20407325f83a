#pragma once
// Inference with a segmentation network: images to network tensors (the authors' test
// preprocessing, or the images as they are), then eval-mode logits and per-pixel labels.
// `heatnet infer` is built on it; pseudo-labelling can call predict() on its own batches.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "heatnet/data/preprocess.hpp"
#include "heatnet/io/image.hpp"
#include "heatnet/nn/segmentation_net.hpp"

namespace heatnet::nn {

// The network's inputs for one image pair, (1, C, H, W) each; `thermal` is undefined for an
// RGB-only network, and a thermal-only network reads its image from `image`.
struct InferenceInput {
  Tensor image, thermal;
  int width = 0, height = 0;
};

// rgb: 8- or 16-bit, 3 or 4 channels (a fourth is dropped); thermal: 16-bit raw counts
// (clipped to [21800, 25000] as the authors do) or 8-bit (v / 255), one channel, the RGB
// image's size. Null pointers for the modality the network does not read. With `resize` the
// authors' test preprocessing (resize to 960x320, columns [148, 852)); without, the images
// as they are, whose sides must be multiples of 8 (the network's output stride). `names`
// are the files, for errors.
InferenceInput prepare_inference(Modality modality, const io::Image* rgb, const io::Image* thermal, bool resize,
                                 const std::string& rgb_name = "rgb", const std::string& thermal_name = "thermal",
                                 const data::PreprocessConfig& preprocess = {});

struct PredictOptions {
  bool training_mode = false;  // the authors' evaluation in training mode (batch statistics)
  bool logits = true;          // also download the logits
};

struct Prediction {
  int64_t batch = 0, classes = 0, height = 0, width = 0;
  std::vector<float> logits;      // (N, classes, H, W), if asked
  std::vector<uint8_t> labels;    // (N, H, W), torch.argmax (the first maximum)
  std::vector<float> confidence;  // (N, H, W), the winning softmax probability
};

// Forward without gradients in eval mode (or training mode if asked), argmax and confidence
// on the device; the network's mode is restored afterwards. Every command that predicts
// (infer, eval, pseudo-label, the trainer's evaluation) goes through here.
Prediction predict(SegmentationNet& net, const Tensor& image, const Tensor& thermal = {}, const PredictOptions& options = {});

}  // namespace heatnet::nn
