#include "heatnet/train/config.hpp"

#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "heatnet/error.hpp"

namespace heatnet::train {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Reads one JSON object strictly: each key read is remembered, and finish() names the first
// key nobody asked for. Types are checked per key (an integer is not a string, a fraction is
// not an integer).
class Section {
 public:
  Section(const json& j, std::string prefix, std::string source)
      : j_(j), prefix_(std::move(prefix)), source_(std::move(source)) {
    if (!j_.is_object()) fail(prefix_.empty() ? "the top level" : prefix_, "must be an object");
  }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw UsageError(source_ + ": " + key + " " + what);
  }
  std::string key(const std::string& k) const { return prefix_.empty() ? k : prefix_ + "." + k; }
  const json* find(const std::string& k) {
    seen_.insert(k);
    auto it = j_.find(k);
    return it == j_.end() ? nullptr : &*it;
  }
  void get(const std::string& k, std::string& out) {
    if (auto* v = find(k)) {
      if (!v->is_string()) fail(key(k), "must be a string");
      out = v->get<std::string>();
    }
  }
  void get(const std::string& k, fs::path& out, const fs::path& base) {
    std::string s;
    if (find(k) == nullptr) return;
    get(k, s);
    out = s.empty() || fs::path(s).is_absolute() || base.empty() ? fs::path(s) : base / s;
  }
  void get(const std::string& k, bool& out) {
    if (auto* v = find(k)) {
      if (!v->is_boolean()) fail(key(k), "must be true or false");
      out = v->get<bool>();
    }
  }
  template <class T>
    requires std::is_integral_v<T>
  void get(const std::string& k, T& out) {
    if (auto* v = find(k)) {
      if (!v->is_number_integer()) fail(key(k), "must be an integer");
      if constexpr (std::is_unsigned_v<T>)
        if (v->get<int64_t>() < 0) fail(key(k), "must not be negative");
      out = v->get<T>();
    }
  }
  template <class T>
    requires std::is_floating_point_v<T>
  void get(const std::string& k, T& out) {
    if (auto* v = find(k)) {
      if (!v->is_number()) fail(key(k), "must be a number");
      out = v->get<T>();
    }
  }
  template <class T>
  void get(const std::string& k, std::vector<T>& out) {
    if (auto* v = find(k)) {
      if (!v->is_array()) fail(key(k), "must be a list of integers");
      out.clear();
      for (const auto& e : *v) {
        if (!e.is_number_integer()) fail(key(k), "must be a list of integers");
        out.push_back(e.get<T>());
      }
    }
  }
  Section sub(const std::string& k) {
    static const json empty = json::object();
    const json* v = find(k);
    return Section(v ? *v : empty, key(k), source_);
  }
  void finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it)
      if (!seen_.count(it.key())) fail(key(it.key()), "is not a known key");
  }
  template <class T>
  void one_of(const std::string& k, const T& value, std::initializer_list<T> allowed) const {
    for (const auto& a : allowed)
      if (a == value) return;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    fail(key(k), "must be one of " + list + " (got '" + std::string(value) + "')");
  }

 private:
  const json& j_;
  std::string prefix_, source_;
  std::set<std::string> seen_;
};

void read_model(Section s, ModelSpec& m, const fs::path& base) {
  s.get("preset", m.preset);
  s.get("modality", m.modality);
  s.one_of<std::string>("modality", m.modality, {"rgb", "thermal", "rgbt"});
  s.get("classes", m.classes);
  s.get("width", m.width);
  s.get("bottleneck", m.bottleneck);
  s.get("up", m.up);
  s.get("blocks", m.blocks);
  s.get("dropout_bottleneck", m.dropout_bottleneck);
  s.get("dropout_up", m.dropout_up);
  s.get("init_seed", m.init_seed);
  s.get("init_conv_std", m.init_conv_std);
  s.get("init_bn_std", m.init_bn_std);
  s.get("init_checkpoint", m.init_checkpoint, base);
  s.finish();
  if (!m.blocks.empty() && m.blocks.size() != 4) s.fail(s.key("blocks"), "must list 4 block counts");
  if (!m.up.empty() && m.up.size() != 3) s.fail(s.key("up"), "must list 3 channel counts");
  try {
    (void)m.resolve();
  } catch (const UsageError& e) {
    s.fail(s.key("preset"), e.what());
  }
}

void read_optim(Section s, OptimSpec& o) {
  s.get("name", o.name);
  s.one_of<std::string>("name", o.name, {"rmsprop", "sgd", "adam", "adamw"});
  if (o.name == "adamw") o.weight_decay = 1e-2f;  // torch.optim.AdamW's default
  s.get("lr", o.lr);
  s.get("momentum", o.momentum);
  s.get("weight_decay", o.weight_decay);
  s.get("dampening", o.dampening);
  s.get("alpha", o.alpha);
  s.get("eps", o.eps);
  s.get("beta1", o.beta1);
  s.get("beta2", o.beta2);
  s.get("nesterov", o.nesterov);
  s.get("centered", o.centered);
  s.get("amsgrad", o.amsgrad);
  s.get("schedule", o.schedule);
  s.one_of<std::string>("schedule", o.schedule, {"step", "poly", "constant"});
  s.get("step_epochs", o.step_epochs);
  s.get("gamma", o.gamma);
  s.get("poly_power", o.poly_power);
  s.finish();
  if (!(o.lr > 0)) s.fail(s.key("lr"), "must be positive");
  if (o.step_epochs < 1) s.fail(s.key("step_epochs"), "must be at least 1");
}

json optim_json(const OptimSpec& o) {
  return {{"name", o.name},         {"lr", o.lr},           {"momentum", o.momentum},   {"weight_decay", o.weight_decay},
          {"dampening", o.dampening}, {"alpha", o.alpha},   {"eps", o.eps},             {"beta1", o.beta1},
          {"beta2", o.beta2},       {"nesterov", o.nesterov}, {"centered", o.centered}, {"amsgrad", o.amsgrad},
          {"schedule", o.schedule}, {"step_epochs", o.step_epochs}, {"gamma", o.gamma}, {"poly_power", o.poly_power}};
}

json model_json(const ModelSpec& m) {
  return {{"preset", m.preset},
          {"modality", m.modality},
          {"classes", m.classes},
          {"width", m.width},
          {"bottleneck", m.bottleneck},
          {"up", m.up},
          {"blocks", m.blocks},
          {"dropout_bottleneck", m.dropout_bottleneck},
          {"dropout_up", m.dropout_up},
          {"init_seed", m.init_seed},
          {"init_conv_std", m.init_conv_std},
          {"init_bn_std", m.init_bn_std},
          {"init_checkpoint", m.init_checkpoint.string()}};
}

json parse_json(const std::string& text, const std::string& source) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    throw InputError(source + ": not valid JSON (" + what.substr(what.find(']') + 2) + ")");
  }
}

}  // namespace

std::string default_modality(const std::string& preset) {
  const nn::Modality m = nn::segmentation_preset(preset).modality;
  return m == nn::Modality::RgbtLateFusion || m == nn::Modality::RgbtEarlyFusion ? "rgbt" : "rgb";
}

nn::SegmentationConfig ModelSpec::resolve() const {
  nn::Modality single = modality == "thermal" ? nn::Modality::Thermal : nn::Modality::Rgb;
  nn::SegmentationConfig c = nn::segmentation_preset(preset, single, classes);
  bool multi = c.modality == nn::Modality::RgbtLateFusion || c.modality == nn::Modality::RgbtEarlyFusion;
  if (multi != (modality == "rgbt"))
    throw UsageError("preset " + preset + " is " + (multi ? "an RGB-T network (modality rgbt)" : "a one-modality network (modality rgb or thermal)") +
                     ", not modality " + modality);
  if (width > 0) c.backbone.width = width;
  if (bottleneck > 0) c.head.bottleneck = bottleneck;
  if (!up.empty()) c.head.up = up;
  if (!blocks.empty()) std::copy(blocks.begin(), blocks.end(), c.backbone.blocks.begin());
  if (dropout_bottleneck >= 0) c.head.dropout_bottleneck = dropout_bottleneck;
  if (dropout_up >= 0) c.head.dropout_up = dropout_up;
  return c;
}

TrainConfig parse_config(const std::string& text, const std::string& source, const fs::path& base) {
  json j = parse_json(text, source);
  TrainConfig c;
  Section top(j, "", source);
  top.get("name", c.name);
  read_model(top.sub("model"), c.model, base);
  read_optim(top.sub("optimizer"), c.optimizer);
  {
    Section s = top.sub("data");
    auto& d = c.data;
    s.get("source", d.source);
    s.one_of<std::string>("source", d.source, {"freiburg", "vistas"});
    s.get("train_root", d.train_root, base);
    s.get("label_root", d.label_root, base);
    s.get("label_folder", d.label_folder);
    s.get("test_root", d.test_root, base);
    s.get("scale", d.scale);
    s.get("flip_p", d.flip_p);
    s.get("rotate_p", d.rotate_p);
    s.get("max_rotation_deg", d.max_rotation_deg);
    s.get("brightness", d.brightness);
    s.get("contrast", d.contrast);
    s.get("saturation", d.saturation);
    s.get("max_train_frames", d.max_train_frames);
    s.get("max_night_frames", d.max_night_frames);
    s.get("max_test_frames", d.max_test_frames);
    s.get("preload", d.preload);
    s.finish();
    if (d.train_root.empty()) s.fail(s.key("train_root"), "is required");
    if (!(d.scale > 0)) s.fail(s.key("scale"), "must be positive");
  }
  {
    Section s = top.sub("night_teacher");
    auto& n = c.night_teacher;
    s.get("checkpoint", n.checkpoint, base);
    s.get("confidence_weighted", n.confidence_weighted);
    s.get("normalize", n.normalize);
    s.one_of<std::string>("normalize", n.normalize, {"all", "counted", "weights"});
    s.get("weight", n.weight);
    s.finish();
  }
  {
    Section s = top.sub("adversarial");
    auto& a = c.adversarial;
    s.get("enabled", a.enabled);
    s.get("lambda", a.lambda);
    s.get("day_target", a.day_target);
    s.get("night_target", a.night_target);
    s.get("input", a.input);
    s.one_of<std::string>("input", a.input, {"logits", "softmax"});
    s.get("upsample", a.upsample);
    s.get("ndf", a.ndf);
    s.get("own_optimizer", a.own_optimizer);
    a.optimizer = c.optimizer;
    read_optim(s.sub("optimizer"), a.optimizer);
    s.finish();
    if (a.day_target == a.night_target) s.fail(s.key("day_target"), "must differ from night_target");
  }
  top.get("epochs", c.epochs);
  top.get("max_iterations_per_epoch", c.max_iterations_per_epoch);
  top.get("batch", c.batch);
  top.get("seed", c.seed);
  top.get("ignore_index", c.ignore_index);
  top.get("day_weight", c.day_weight);
  top.get("eval_every_epochs", c.eval_every_epochs);
  top.get("eval_training_mode", c.eval_training_mode);
  top.get("log_every", c.log_every);
  top.get("stop_after", c.stop_after);
  top.finish();
  if (c.epochs < 1) top.fail("epochs", "must be at least 1");
  if (c.batch < 1) top.fail("batch", "must be at least 1");
  if (c.max_iterations_per_epoch < 1) top.fail("max_iterations_per_epoch", "must be at least 1");
  if (c.eval_every_epochs < 1) top.fail("eval_every_epochs", "must be at least 1");
  if (c.log_every < 1) top.fail("log_every", "must be at least 1");
  if (c.data.source == "vistas" && (c.adversarial.enabled || !c.night_teacher.checkpoint.empty()))
    top.fail("data.source", "vistas has no night frames: adversarial and night_teacher need freiburg");
  if (c.data.source == "vistas" && c.model.modality != "rgb") top.fail("model.modality", "must be rgb for data.source vistas");
  return c;
}

TrainConfig load_config(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot read the config");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_config(ss.str(), path.string());  // relative paths: from the working folder
}

std::string config_to_json(const TrainConfig& c) {
  const auto& d = c.data;
  const auto& n = c.night_teacher;
  const auto& a = c.adversarial;
  json j = {{"name", c.name},
            {"model", model_json(c.model)},
            {"optimizer", optim_json(c.optimizer)},
            {"data",
             {{"source", d.source},
              {"train_root", d.train_root.string()},
              {"label_root", d.label_root.string()},
              {"label_folder", d.label_folder},
              {"test_root", d.test_root.string()},
              {"scale", d.scale},
              {"flip_p", d.flip_p},
              {"rotate_p", d.rotate_p},
              {"max_rotation_deg", d.max_rotation_deg},
              {"brightness", d.brightness},
              {"contrast", d.contrast},
              {"saturation", d.saturation},
              {"max_train_frames", d.max_train_frames},
              {"max_night_frames", d.max_night_frames},
              {"max_test_frames", d.max_test_frames},
              {"preload", d.preload}}},
            {"night_teacher",
             {{"checkpoint", n.checkpoint.string()},
              {"confidence_weighted", n.confidence_weighted},
              {"normalize", n.normalize},
              {"weight", n.weight}}},
            {"adversarial",
             {{"enabled", a.enabled},
              {"lambda", a.lambda},
              {"day_target", a.day_target},
              {"night_target", a.night_target},
              {"input", a.input},
              {"upsample", a.upsample},
              {"ndf", a.ndf},
              {"own_optimizer", a.own_optimizer},
              {"optimizer", optim_json(a.optimizer)}}},
            {"epochs", c.epochs},
            {"max_iterations_per_epoch", c.max_iterations_per_epoch},
            {"batch", c.batch},
            {"seed", c.seed},
            {"ignore_index", c.ignore_index},
            {"day_weight", c.day_weight},
            {"eval_every_epochs", c.eval_every_epochs},
            {"eval_training_mode", c.eval_training_mode},
            {"log_every", c.log_every},
            {"stop_after", c.stop_after}};
  return j.dump(2) + "\n";
}

std::string model_to_json(const ModelSpec& m) { return model_json(m).dump(); }

ModelSpec model_from_json(const std::string& text, const std::string& source) {
  json j = parse_json(text, source);
  ModelSpec m;
  read_model(Section(j, "model", source), m, {});
  return m;
}

void check_paths(const TrainConfig& c) {
  auto need = [](const fs::path& p, const std::string& key, bool dir) {
    if (p.empty()) return;
    if (dir ? !fs::is_directory(p) : !fs::is_regular_file(p))
      throw InputError(p.string() + ": " + (dir ? "folder" : "file") + " not found (" + key + ")");
  };
  need(c.data.train_root, "data.train_root", true);
  need(c.data.label_root, "data.label_root", true);
  need(c.data.test_root, "data.test_root", true);
  need(c.model.init_checkpoint, "model.init_checkpoint", false);
  need(c.night_teacher.checkpoint, "night_teacher.checkpoint", false);
}

}  // namespace heatnet::train
