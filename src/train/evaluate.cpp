#include "heatnet/train/evaluate.hpp"

#include "heatnet/autograd/var.hpp"
#include "heatnet/nn/checkpoint.hpp"
#include "heatnet/nn/infer.hpp"
#include "heatnet/train/model_io.hpp"
#include "frames.hpp"

namespace heatnet::train {

std::vector<std::vector<int32_t>> predict(nn::SegmentationNet& net, const std::string& modality,
                                          const std::vector<data::Prepared>& frames, bool training_mode, int batch) {
  std::vector<std::vector<int32_t>> out;
  for (size_t i = 0; i < frames.size();) {
    // Frames of one split share their size; batch those that do.
    size_t j = i;
    std::vector<float> rgb, thermal;
    while (j < frames.size() && j - i < size_t(batch) && frames[j].width == frames[i].width && frames[j].height == frames[i].height) {
      rgb.insert(rgb.end(), frames[j].rgb.begin(), frames[j].rgb.end());
      thermal.insert(thermal.end(), frames[j].thermal.begin(), frames[j].thermal.end());
      ++j;
    }
    const int64_t n = int64_t(j - i), h = frames[i].height, w = frames[i].width;
    nn::PredictOptions options;
    options.training_mode = training_mode;
    options.logits = false;
    const auto labels = predict(net, modality, Tensor::from<float>({n, 3, h, w}, rgb), Tensor::from<float>({n, 1, h, w}, thermal), options).labels;
    for (int64_t k = 0; k < n; ++k)
      out.emplace_back(labels.begin() + k * h * w, labels.begin() + (k + 1) * h * w);
    i = j;
  }
  return out;
}

eval::ConfusionMatrix confusion(const std::vector<data::Prepared>& frames, const std::vector<std::vector<int32_t>>& predicted,
                                int classes) {
  eval::ConfusionMatrix m(classes);
  for (size_t i = 0; i < frames.size(); ++i) {
    std::vector<int32_t> truth(frames[i].label.begin(), frames[i].label.end());
    m.add(truth, predicted[i]);
  }
  return m;
}

eval::ModelRow evaluate_day_night(nn::SegmentationNet& net, const std::string& modality, const std::string& name,
                                  const std::vector<data::Prepared>& day, const std::vector<data::Prepared>& night,
                                  bool training_mode) {
  const eval::Protocol p = eval::freiburg_protocol();
  eval::ModelRow row;
  row.model = name;
  row.day = eval::score(confusion(day, predict(net, modality, day, training_mode), p.classes), p);
  row.night = eval::score(confusion(night, predict(net, modality, night, training_mode), p.classes), p);
  row.combined = eval::combine_day_night(row.day, row.night, p);
  return row;
}

eval::ModelRow evaluate_checkpoint(const std::filesystem::path& checkpoint, const std::filesystem::path& test_root,
                                   const std::string& name, double scale, bool training_mode, const std::string& arch,
                                   const std::string& modality) {
  LoadedModel m;
  if (arch.empty()) {
    m = load_model(checkpoint);
  } else {
    m.spec.preset = arch;
    m.spec.modality = modality.empty() ? default_modality(arch) : modality;
    m.net = build_model(m.spec);
    nn::load_weights(*m.net, checkpoint, arch);
  }
  DataSpec d;
  d.test_root = test_root;
  d.scale = scale;
  auto day = load_test_split(d, "day"), night = load_test_split(d, "night");
  return evaluate_day_night(*m.net, m.spec.modality, name, day, night, training_mode);
}

}  // namespace heatnet::train
