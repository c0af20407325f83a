#pragma once
// Networks built from a ModelSpec, and checkpoints that carry their architecture: the
// safetensors metadata key "heatnet.model" holds the ModelSpec as JSON, so a teacher or a
// pseudo-labeller needs only the checkpoint path.
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "heatnet/nn/infer.hpp"
#include "heatnet/nn/segmentation_net.hpp"
#include "heatnet/train/config.hpp"

namespace heatnet::train {

std::unique_ptr<nn::SegmentationNet> build_model(const ModelSpec& spec);

struct LoadedModel {
  ModelSpec spec;
  std::unique_ptr<nn::SegmentationNet> net;
};
// Architecture from the checkpoint's metadata, weights strictly loaded. InputError naming the
// file if it is not a heatnet training checkpoint.
LoadedModel load_model(const std::filesystem::path& checkpoint);
void save_model(nn::SegmentationNet& net, const ModelSpec& spec, const std::filesystem::path& path,
                std::map<std::string, std::string> metadata = {});

// nn::predict on the inputs `modality` reads (rgb, thermal or both).
nn::Prediction predict(nn::SegmentationNet& net, const std::string& modality, const Tensor& rgb, const Tensor& thermal,
                       const nn::PredictOptions& options = {});

// Runs the network on the inputs its modality reads (rgb, thermal or both).
autograd::Var run_model(nn::SegmentationNet& net, const std::string& modality, const autograd::Var& rgb,
                        const autograd::Var& thermal);

}  // namespace heatnet::train
