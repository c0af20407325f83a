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

void load_weights(nn::SegmentationNet& net, const fs::path& checkpoint) {
  if (!fs::is_regular_file(checkpoint)) throw InputError(checkpoint.string() + ": checkpoint not found");
  auto report = nn::load_checkpoint(net, checkpoint, false);
  if (report.clean()) return;
  // One line: the counts and the first name of each kind.
  std::string msg = checkpoint.string() + ": a checkpoint of another architecture (";
  auto part = [&](const char* what, const std::vector<std::string>& v) {
    if (v.empty()) return;
    msg += std::to_string(v.size()) + " " + what + ", e.g. " + v.front() + "; ";
  };
  part("missing", report.missing);
  part("unexpected", report.unexpected);
  part("mis-shaped", report.mismatched);
  msg.resize(msg.size() - 2);
  throw InputError(msg + ")");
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
  load_weights(*m.net, checkpoint);
  return m;
}

void save_model(nn::SegmentationNet& net, const ModelSpec& spec, const fs::path& path,
                std::map<std::string, std::string> metadata) {
  ModelSpec s = spec;
  s.init_checkpoint.clear();
  metadata["heatnet.model"] = model_to_json(s);
  nn::save_checkpoint(net, path, metadata);
}

autograd::Var run_model(nn::SegmentationNet& net, const std::string& modality, const autograd::Var& rgb,
                        const autograd::Var& thermal) {
  if (modality == "rgb") return net.forward(rgb);
  if (modality == "thermal") return net.forward(thermal);
  return net.forward(rgb, thermal);
}

}  // namespace heatnet::train
