#include "heatnet/nn/pretrained.hpp"

#include <map>
#include <set>

#include "heatnet/error.hpp"
#include "heatnet/io/safetensors.hpp"

namespace heatnet::nn {
namespace {

bool starts_with(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }

struct Source {
  std::filesystem::path path;
  std::map<std::string, io::StoredTensor> tensors;
  std::set<std::string> used;

  const io::StoredTensor& get(const std::string& key) {
    auto it = tensors.find(key);
    if (it == tensors.end())
      throw InputError(path.string() + ": no '" + key + "' (not torchvision ResNet weights for this network?)");
    used.insert(key);
    return it->second;
  }
};

std::string shape_of(const std::vector<int64_t>& s) {
  std::string out = "[";
  for (size_t i = 0; i < s.size(); ++i) out += (i ? ", " : "") + std::to_string(s[i]);
  return out + "]";
}

void require_shape(const Source& src, const std::string& key, const std::vector<int64_t>& have, const Shape& want) {
  if (std::vector<int64_t>(want.begin(), want.end()) != have)
    throw InputError(src.path.string() + ": '" + key + "' is " + shape_of(have) + ", the network needs " +
                     shape_string(want) + " (another ResNet depth or width?)");
}

// Mean over the input channels of a conv weight [O, I, K, K] -> [O, 1, K, K].
std::vector<float> channel_mean(const std::vector<float>& w, const std::vector<int64_t>& s) {
  int64_t o = s[0], in = s[1], k = s[2] * s[3];
  std::vector<float> out(size_t(o * k), 0.0f);
  for (int64_t a = 0; a < o; ++a)
    for (int64_t j = 0; j < k; ++j) {
      double sum = 0;
      for (int64_t c = 0; c < in; ++c) sum += w[size_t((a * in + c) * k + j)];
      out[size_t(a * k + j)] = float(sum / double(in));
    }
  return out;
}

}  // namespace

PretrainedReport load_imagenet_backbone(SegmentationNet& net, const std::filesystem::path& file) {
  Source src{file, {}, {}};
  for (auto& [key, t] : io::read_safetensors(file).tensors)
    src.tensors[starts_with(key, "module.") ? key.substr(7) : key] = std::move(t);
  PretrainedReport report;
  StateDict state = net.state_dict();
  StateDict updates;
  const Modality modality = net.config.modality;
  for (const auto& [name, target] : state) {
    if (!starts_with(name, "feats.")) continue;
    std::string ours = name.substr(6);
    const Shape& want = target.shape();
    auto put = [&](std::vector<float> v) { updates[name] = Tensor::from<float>(want, v); };
    // The torchvision name: the thermal branch copies the RGB one.
    std::string tv = ours;
    bool derived = false;
    for (const char* branch : {"layer1_2.", "layer2_2."})
      if (starts_with(ours, branch)) tv = ours.substr(0, 6) + ours.substr(8), derived = true;
    if (starts_with(ours, "bn1_2.")) tv = "bn1." + ours.substr(6), derived = true;
    if (ours == "conv1_2.weight" || (ours == "conv1.weight" && modality != Modality::Rgb && modality != Modality::RgbtLateFusion)) {
      const io::StoredTensor& w = src.get("conv1.weight");
      require_shape(src, "conv1.weight", w.shape, {want[0], 3, want[2], want[3]});
      std::vector<float> rgb = w.to_float(), mean = channel_mean(rgb, w.shape);
      if (want[1] == 1) {
        put(mean);
      } else {  // early fusion: R, G, B filters, then their mean for thermal
        int64_t k = want[2] * want[3];
        std::vector<float> v(size_t(want[0] * 4 * k));
        for (int64_t o = 0; o < want[0]; ++o)
          for (int64_t c = 0; c < 4; ++c)
            for (int64_t j = 0; j < k; ++j)
              v[size_t((o * 4 + c) * k + j)] = c < 3 ? rgb[size_t((o * 3 + c) * k + j)] : mean[size_t(o * k + j)];
        put(v);
      }
      report.derived.push_back(name);
      continue;
    }
    if (modality == Modality::RgbtLateFusion && ours == "layer3.0.conv1.weight") {
      const io::StoredTensor& w = src.get(tv);
      require_shape(src, tv, w.shape, {want[0], want[1] / 2, want[2], want[3]});
      std::vector<float> half = w.to_float(), v(size_t(target.numel()));
      int64_t in = want[1] / 2, k = want[2] * want[3];
      for (int64_t o = 0; o < want[0]; ++o)
        for (int64_t c = 0; c < 2 * in; ++c)
          for (int64_t j = 0; j < k; ++j) v[size_t((o * 2 * in + c) * k + j)] = 0.5f * half[size_t((o * in + c % in) * k + j)];
      put(v);
      report.derived.push_back(name);
      continue;
    }
    const io::StoredTensor& t = src.get(tv);
    require_shape(src, tv, t.shape, want);
    if (target.dtype() == DType::I64) {
      bool integer = t.type == io::StoredType::I64 || t.type == io::StoredType::I32 || t.type == io::StoredType::U8;
      updates[name] = integer ? Tensor::from<int64_t>(want, t.to_int64()) : Tensor::zeros(want, DType::I64);
    } else {
      put(t.to_float());
    }
    (derived ? report.derived : report.copied).push_back(name);
  }
  for (auto& [name, t] : updates) state[name] = t;
  net.load_state_dict(state, true, file.string());
  for (const auto& [key, t] : src.tensors)
    if (!src.used.count(key)) report.unused.push_back(key);
  return report;
}

}  // namespace heatnet::nn
