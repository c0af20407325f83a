#include "heatnet/train/model_io.hpp"

#include "heatnet/error.hpp"
#include "heatnet/io/safetensors.hpp"
#include "heatnet/nn/checkpoint.hpp"

namespace heatnet::train {
namespace fs = std::filesystem;

std::unique_ptr<nn::SegmentationNet> build_model(const ModelSpec& spec) {
  nn::Init init;
  init.seed = spec.init_seed;
  init.conv_std = spec.init_conv_std;
  init.bn_std = spec.init_bn_std;
  return std::make_unique<nn::SegmentationNet>(spec.resolve(), init);
}

LoadedModel load_model(const fs::path& checkpoint) {
  if (!fs::is_regular_file(checkpoint)) throw InputError(checkpoint.string() + ": checkpoint not found");
  auto file = io::read_safetensors(checkpoint);
  auto it = file.metadata.find("heatnet.model");
  if (it == file.metadata.end())
    throw InputError(checkpoint.string() + ": no heatnet.model metadata (not written by heatnet train)");
  LoadedModel m;
  m.spec = model_from_json(it->second, checkpoint.string());
  m.spec.init_checkpoint.clear();
  m.net = build_model(m.spec);
  nn::load_weights(*m.net, checkpoint, m.spec.preset);
  return m;
}

void save_model(nn::SegmentationNet& net, const ModelSpec& spec, const fs::path& path,
                std::map<std::string, std::string> metadata) {
  ModelSpec s = spec;
  s.init_checkpoint.clear();
  metadata["heatnet.model"] = model_to_json(s);
  nn::save_checkpoint(net, path, metadata);
}

nn::Prediction predict(nn::SegmentationNet& net, const std::string& modality, const Tensor& rgb, const Tensor& thermal,
                       const nn::PredictOptions& options) {
  if (modality == "thermal") return nn::predict(net, thermal, {}, options);
  return nn::predict(net, rgb, modality == "rgbt" ? thermal : Tensor{}, options);
}

autograd::Var run_model(nn::SegmentationNet& net, const std::string& modality, const autograd::Var& rgb,
                        const autograd::Var& thermal) {
  if (modality == "rgb") return net.forward(rgb);
  if (modality == "thermal") return net.forward(thermal);
  return net.forward(rgb, thermal);
}

}  // namespace heatnet::train
