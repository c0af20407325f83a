#pragma once
// A training run's configuration: every hyper-parameter of the paper and of the authors' code,
// with their values as defaults (REFERENCE.md, "Training as coded by the authors"). Read from
// JSON; an unknown key, a value of the wrong type, a missing data folder or checkpoint
// is one UsageError/InputError naming the key or file, thrown before any work starts.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "heatnet/nn/presets.hpp"

namespace heatnet::train {

// "model": an architecture preset plus overrides (-1 / empty = the preset's value).
struct ModelSpec {
  std::string preset = "heatnet-r50";
  std::string modality = "rgbt";  // rgb | thermal (pspnet-*), rgbt (heatnet-*)
  int64_t classes = 13;
  int64_t width = -1, bottleneck = -1;
  std::vector<int64_t> up;
  std::vector<int> blocks;
  float dropout_bottleneck = -1, dropout_up = -1;
  uint32_t init_seed = 1;
  float init_conv_std = 0.02f, init_bn_std = 0.02f;  // the authors' N(0, 0.02), N(1, 0.02)
  std::filesystem::path init_checkpoint;               // start from these weights (stage 2)
  nn::SegmentationConfig resolve() const;             // UsageError naming model.preset / model.modality
};

// The modality a preset reads by default: "rgbt" for the RGB-T presets, else "rgb" (a
// one-modality preset also runs on "thermal"). UsageError for an unknown preset.
std::string default_modality(const std::string& preset);

// "optimizer": torch.optim semantics; the schedule runs per epoch (step) or per iteration (poly).
struct OptimSpec {
  std::string name = "rmsprop";  // rmsprop | sgd | adam | adamw
  float lr = 1e-4f;
  float momentum = 0, weight_decay = 0, dampening = 0;
  float alpha = 0.99f, eps = 1e-8f, beta1 = 0.9f, beta2 = 0.999f;
  bool nesterov = false, centered = false, amsgrad = false;
  std::string schedule = "step";  // step | poly | constant
  int step_epochs = 30;
  float gamma = 0.5f, poly_power = 0.9f;
};

// "data": where frames come from and how they are prepared.
struct DataSpec {
  std::string source = "freiburg";            // freiburg (RGB-T pairs) | vistas (labelled RGB)
  std::filesystem::path train_root;           // freiburg/train, or the Vistas root
  std::filesystem::path label_root;           // parallel tree holding the label folders (empty: in the drives)
  std::string label_folder = "fl_rgb_labels";
  std::filesystem::path test_root;            // freiburg/test (day and night, with labels)
  double scale = 1;                           // of the authors' geometry (960x320 resize, 640x320 crop)
  double flip_p = 0.5, rotate_p = 0.5, max_rotation_deg = 20;
  double brightness = 0.2, contrast = 0.2, saturation = 0.2;
  int max_train_frames = 0, max_night_frames = 0, max_test_frames = 0;  // 0 = all
  bool preload = true;                        // decode every frame once and keep it in memory
};

// "night_teacher": night supervision from another network's argmax (stage 1: the thermal
// teacher, weighted by its max softmax probability; distillation: the best RGB-T model, unweighted).
struct NightTeacherSpec {
  std::filesystem::path checkpoint;  // empty: no night supervision
  bool confidence_weighted = true;
  std::string normalize = "all";     // all (the authors': mean over all pixels) | counted | weights
  float weight = 1;
};

// "adversarial": LSGAN output-space adaptation with an FCDiscriminator.
struct AdversarialSpec {
  bool enabled = false;
  float lambda = 0.01f;
  float day_target = 1, night_target = 0;  // the authors' code; the paper writes day 0, night 1
  std::string input = "logits";            // logits (the authors' code) | softmax (AdaptSegNet, the paper)
  bool upsample = true;                    // the authors upsample the 1/32 scores to the input size
  int64_t ndf = -1;                        // -1: discriminator_preset of the model
  bool own_optimizer = false;              // false: the segmentation optimiser's settings
  OptimSpec optimizer;                     // used when own_optimizer
};

struct TrainConfig {
  std::string name = "run";
  ModelSpec model;
  OptimSpec optimizer;
  DataSpec data;
  NightTeacherSpec night_teacher;
  AdversarialSpec adversarial;
  int epochs = 100;
  int max_iterations_per_epoch = 501;  // the authors cap an epoch at 501 iterations
  int batch = 8;
  uint64_t seed = 1;
  int ignore_index = 13;
  float day_weight = 1;
  int eval_every_epochs = 1;
  bool eval_training_mode = false;     // the authors evaluated with BN/dropout in training mode
  int log_every = 10;                  // iterations between metrics rows
  int stop_after = 0;                  // stop after this many iterations (tests of --resume); 0 = all
};

// Parses JSON text (YAML is not read: yaml-cpp is not a dependency). Relative paths resolve
// against `base` (load_config: the working folder, so configs can name runs/<stage>/...).
TrainConfig parse_config(const std::string& text, const std::string& source, const std::filesystem::path& base = {});
TrainConfig load_config(const std::filesystem::path& path);
// The resolved configuration as JSON (every key, defaults included); parse_config reads it back.
std::string config_to_json(const TrainConfig& c);
std::string model_to_json(const ModelSpec& m);
ModelSpec model_from_json(const std::string& text, const std::string& source);
// Checks files and folders exist (one InputError naming the key and path).
void check_paths(const TrainConfig& c);

}  // namespace heatnet::train
