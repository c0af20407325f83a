#include "heatnet/nn/checkpoint.hpp"

#include "heatnet/error.hpp"
#include "heatnet/io/safetensors.hpp"

namespace heatnet::nn {

static const char* const kPrefixes[] = {"module.", "trgb_segnet.", "critics.0."};

std::string strip_known_prefix(const std::string& key, const std::map<std::string, bool>& names) {
  if (names.count(key)) return key;
  for (const char* p : kPrefixes) {
    std::string prefix = p;
    if (key.rfind(prefix, 0) == 0) {
      std::string rest = key.substr(prefix.size());
      // "module." may wrap one of the others: module.trgb_segnet.conv1.weight
      std::string inner = strip_known_prefix(rest, names);
      if (names.count(inner)) return inner;
    }
  }
  return key;
}

void save_checkpoint(Module& module, const std::filesystem::path& path, const std::map<std::string, std::string>& metadata) {
  io::SafetensorsFile file;
  file.metadata = metadata;
  file.metadata.emplace("format", "pt");  // what safetensors' PyTorch loader expects
  for (const auto& [name, t] : module.state_dict()) {
    std::vector<int64_t> shape(t.shape().begin(), t.shape().end());
    switch (t.dtype()) {
      case DType::F32: file.tensors[name] = io::StoredTensor::from_float(shape, t.to_vector<float>()); break;
      case DType::I64: file.tensors[name] = io::StoredTensor::from_int64(shape, t.to_vector<int64_t>()); break;
      case DType::I32: {
        auto v = t.to_vector<int32_t>();
        file.tensors[name] = io::StoredTensor::from_int64(shape, std::vector<int64_t>(v.begin(), v.end()));
        break;
      }
      default: throw Error("save_checkpoint: '" + name + "' has dtype " + dtype_name(t.dtype()) + ", not saved");
    }
  }
  io::write_safetensors(path, file);
}

StateDict read_checkpoint(const std::filesystem::path& path, Module& module, const std::string& part) {
  io::SafetensorsFile file = io::read_safetensors(path);
  std::map<std::string, bool> names;
  std::map<std::string, DType> dtypes;
  for (const auto& [name, t] : module.state_dict()) names[name] = true, dtypes[name] = t.dtype();
  StateDict out;
  size_t kept = 0;
  for (const auto& [key, stored] : file.tensors) {
    std::string name = key;
    if (!part.empty()) {
      if (name.rfind("module.", 0) == 0) name = name.substr(7);
      if (name.rfind(part, 0) != 0) continue;
      name = name.substr(part.size());
    }
    ++kept;
    name = strip_known_prefix(name, names);
    if (out.count(name)) throw InputError(path.string() + ": two entries map to '" + name + "'");
    Shape shape(stored.shape.begin(), stored.shape.end());
    DType want = dtypes.count(name) ? dtypes[name] : DType::F32;
    bool integer_file = stored.type == io::StoredType::I64 || stored.type == io::StoredType::I32 ||
                        stored.type == io::StoredType::U8;
    if (want == DType::I64 && integer_file) {
      out[name] = Tensor::from<int64_t>(shape, stored.to_int64());
    } else if (want == DType::I32 && integer_file) {
      auto v = stored.to_int64();
      out[name] = Tensor::from<int32_t>(shape, std::vector<int32_t>(v.begin(), v.end()));
    } else {
      out[name] = Tensor::from<float>(shape, stored.to_float());
    }
  }
  if (!part.empty() && kept == 0) throw InputError(path.string() + ": no entry under '" + part + "'");
  return out;
}

Module::LoadReport load_checkpoint(Module& module, const std::filesystem::path& path, bool strict, const std::string& part) {
  return module.load_state_dict(read_checkpoint(path, module, part), strict, path.string());
}

void load_weights(Module& module, const std::filesystem::path& path, const std::string& arch) {
  if (!std::filesystem::is_regular_file(path)) throw InputError(path.string() + ": checkpoint not found");
  StateDict state = read_checkpoint(path, module);
  for (auto it = state.begin(); it != state.end();) {
    bool critic = it->first.rfind("critics.", 0) == 0 || it->first.rfind("module.critics.", 0) == 0;
    it = critic ? state.erase(it) : std::next(it);
  }
  Module::LoadReport r = module.load_state_dict(state, false, path.string());
  if (r.clean()) return;
  std::string msg = path.string() + ": not a checkpoint of " + arch + ":";
  auto part = [&](const char* what, const std::vector<std::string>& v) {
    if (!v.empty()) msg += " " + std::to_string(v.size()) + " " + what + " (first '" + v.front() + "');";
  };
  part("missing", r.missing);
  part("unexpected", r.unexpected);
  part("mis-shaped", r.mismatched);
  msg.pop_back();
  throw InputError(msg);
}

}  // namespace heatnet::nn
