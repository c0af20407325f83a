#include "heatnet/train/trainer.hpp"

#include <cmath>
#include <cstdio>
#include <future>
#include <optional>

#include "frames.hpp"
#include "heatnet/autograd/loss_functions.hpp"
#include "heatnet/autograd/nn_functions.hpp"
#include "heatnet/error.hpp"
#include "heatnet/io/atomic_file.hpp"
#include "heatnet/nn/checkpoint.hpp"
#include "heatnet/ops/argmax.hpp"
#include "heatnet/train/evaluate.hpp"
#include "heatnet/train/model_io.hpp"
#include "heatnet/train/optimizer.hpp"
#include "heatnet/train/pictures.hpp"
#include "run_folder.hpp"

namespace heatnet::train {
namespace fs = std::filesystem;
using autograd::Var;

namespace {

float scalar(const Var& v) { return v.value().to_vector<float>()[0]; }

struct Inputs {
  Var day_rgb, day_thermal, night_rgb, night_thermal;
  Tensor day_labels;
};

Inputs upload(const data::Batch& b) {
  const int64_t n = b.size, h = b.height, w = b.width;
  Inputs in;
  in.day_rgb = Var(Tensor::from<float>({n, 3, h, w}, b.day_rgb));
  in.day_thermal = Var(Tensor::from<float>({n, 1, h, w}, b.day_thermal));
  in.day_labels = Tensor::from<int32_t>({n, h, w}, std::vector<int32_t>(b.day_label.begin(), b.day_label.end()));
  if (!b.night_rgb.empty()) {
    in.night_rgb = Var(Tensor::from<float>({n, 3, h, w}, b.night_rgb));
    in.night_thermal = Var(Tensor::from<float>({n, 1, h, w}, b.night_thermal));
  }
  return in;
}

ops::CeNormalize normalize_of(const std::string& s) {
  return s == "all" ? ops::CeNormalize::All : s == "counted" ? ops::CeNormalize::Counted : ops::CeNormalize::Weights;
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// Losses of one iteration (NaN where a term is absent).
struct StepLosses {
  double total = NAN, day = NAN, night = NAN, adv = NAN, disc = NAN;
};

}  // namespace

RunResult run_training(const TrainConfig& c, const RunOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  check_paths(c);
  const auto& a = c.adversarial;
  const bool use_teacher = !c.night_teacher.checkpoint.empty();
  if (o.out.empty()) throw UsageError("no run folder (--out)");

  // Everything that can be wrong with the inputs is found here, before the first iteration.
  auto net = build_model(c.model);
  if (!c.model.init_checkpoint.empty()) nn::load_weights(*net, c.model.init_checkpoint, c.model.preset);
  std::optional<LoadedModel> teacher;
  if (use_teacher) {
    teacher = load_model(c.night_teacher.checkpoint);
    if (teacher->spec.classes != c.model.classes)
      throw InputError(c.night_teacher.checkpoint.string() + ": teacher predicts " + std::to_string(teacher->spec.classes) +
                       " classes, the model " + std::to_string(c.model.classes) + " (night_teacher.checkpoint)");
    teacher->net->eval();
    teacher->net->freeze();
  }
  std::unique_ptr<nn::FCDiscriminator> disc;
  if (a.enabled) {
    nn::Init init;
    init.seed = c.model.init_seed + 7919;
    int64_t ndf = a.ndf > 0 ? a.ndf : nn::discriminator_preset(c.model.preset, c.model.classes).ndf;
    disc = std::make_unique<nn::FCDiscriminator>(c.model.classes, init, ndf);
  }
  Optimizer opt(c.optimizer, *net);
  std::optional<Optimizer> dopt;
  if (disc) dopt.emplace(a.own_optimizer ? a.optimizer : c.optimizer, *disc);

  TrainFrames frames(c);
  std::vector<data::Prepared> test_day, test_night;
  if (!c.data.test_root.empty()) {
    test_day = load_test_split(c.data, "day");
    test_night = load_test_split(c.data, "night");
  }

  const fs::path ck = o.out / "checkpoints";
  const fs::path latest = ck / "latest.safetensors", best_path = ck / "best.safetensors", state_path = ck / "state.safetensors",
                 disc_path = ck / "discriminator.safetensors";
  int64_t start = 0;
  double best_combined = -1;
  RunResult result;
  if (o.resume) {
    if (!fs::exists(latest) || !fs::exists(state_path))
      throw InputError(latest.string() + ": nothing to resume (no latest checkpoint and state)");
    nn::load_weights(*net, latest, c.model.preset);
    auto state = io::read_safetensors(state_path);
    auto meta = [&](const std::string& k) {
      auto it = state.metadata.find(k);
      if (it == state.metadata.end()) throw InputError(state_path.string() + ": no '" + k + "' in the metadata");
      return it->second;
    };
    start = std::stoll(meta("iteration"));
    net->dropout_seed = std::stoull(meta("dropout_seed"));
    best_combined = std::stod(meta("best_combined"));
    opt.load(state, "seg.", state_path.string());
    if (disc) {
      nn::load_checkpoint(*disc, disc_path);
      dopt->load(state, "disc.", state_path.string());
    }
  } else if (fs::exists(latest)) {
    throw InputError(o.out.string() + ": already holds a run (pass --resume to continue it, or another --out)");
  }
  fs::create_directories(ck);
  fs::create_directories(o.out / "samples");
  io::write_atomic(o.out / "config.json", config_to_json(c));

  const int64_t per_epoch =
      std::max<int64_t>(1, std::min<int64_t>(c.max_iterations_per_epoch, int64_t(frames.day_count()) / c.batch));
  const int64_t total = per_epoch * c.epochs;
  const int64_t end = c.stop_after > 0 ? std::min<int64_t>(total, start + c.stop_after) : total;
  const std::string modality = c.model.modality;

  auto save_latest = [&](int64_t iteration) {
    std::map<std::string, std::string> m{{"iteration", std::to_string(iteration)}, {"stage", c.name}};
    save_model(*net, c.model, latest, m);
    if (disc) nn::save_checkpoint(*disc, disc_path, m);
    io::SafetensorsFile state;
    state.metadata = m;
    state.metadata["dropout_seed"] = std::to_string(net->dropout_seed);
    state.metadata["best_combined"] = fmt(best_combined);
    opt.save(state, "seg.");
    if (dopt) dopt->save(state, "disc.");
    io::write_safetensors(state_path, state);
  };
  auto write_curves = [&] {
    auto losses = read_csv_columns(o.out / "metrics.csv", "iteration", {"loss", "day_ce", "night_ce", "adversarial", "discriminator"});
    auto miou = read_csv_columns(o.out / "eval.csv", "iteration", {"day_miou", "night_miou", "combined_miou"});
    write_curves_png(o.out / "curves.png", losses, miou);
  };
  auto evaluate = [&](int64_t iteration) {
    if (test_day.empty() || test_night.empty()) return;
    eval::ModelRow row = evaluate_day_night(*net, modality, c.name, test_day, test_night, c.eval_training_mode);
    result.last = row;
    append_csv(o.out / "eval.csv", "iteration,epoch,day_miou,night_miou,combined_miou",
               std::to_string(iteration) + "," + std::to_string(iteration / per_epoch) + "," + fmt(100 * row.day.miou) + "," +
                   fmt(100 * row.night.miou) + "," + fmt(100 * row.combined.miou));
    if (row.combined.miou > best_combined) {
      best_combined = row.combined.miou;
      result.best = row;
      save_model(*net, c.model, best_path, {{"iteration", std::to_string(iteration)}, {"combined_miou", fmt(row.combined.miou)}});
    }
    auto first = [](const std::vector<data::Prepared>& v) {
      return std::vector<data::Prepared>(v.begin(), v.begin() + std::min<ptrdiff_t>(3, ptrdiff_t(v.size())));
    };
    auto d = first(test_day), n = first(test_night);
    write_samples_png(o.out / "samples" / "day.png", d, predict(*net, modality, d, c.eval_training_mode));
    write_samples_png(o.out / "samples" / "night.png", n, predict(*net, modality, n, c.eval_training_mode));
  };

  ops::CrossEntropyOptions day_ce;
  day_ce.ignore_index = c.ignore_index;
  ops::CrossEntropyOptions night_ce = day_ce;
  night_ce.normalize = normalize_of(c.night_teacher.normalize);
  auto disc_in = [&](const Var& logits) { return a.input == "softmax" ? autograd::softmax(logits) : logits; };

  ProgressBar bar(c.name, start, end, o.progress);
  std::future<data::Batch> next;
  auto fetch = [&](int64_t i) {
    return std::async(std::launch::async, [&frames, &c, i, per_epoch] { return frames.batch(uint64_t(i), c.batch, c.seed, uint64_t(per_epoch)); });
  };
  if (start < end) next = fetch(start);
  int64_t logged = 0, sum_n = 0, disc_n = 0;
  double sum_total = 0, sum_day = 0, sum_night = 0, sum_adv = 0, sum_disc = 0;
  for (int64_t it = start; it < end; ++it) {
    data::Batch batch = next.get();
    if (it + 1 < end) next = fetch(it + 1);
    Inputs in = upload(batch);
    const double lr = scheduled_lr(c.optimizer, it, per_epoch, total);
    StepLosses l;
    if (disc && it % 2 == 0) {
      // Discriminator iteration: the segmentation network's outputs are constants.
      Var ld, ln;
      {
        autograd::NoGrad ng;
        ld = Var(run_model(*net, modality, in.day_rgb, in.day_thermal).value());
        ln = Var(run_model(*net, modality, in.night_rgb, in.night_thermal).value());
      }
      disc->freeze(false);
      disc->zero_grad();
      Var loss = autograd::scale(autograd::add(autograd::mse(disc->forward(disc_in(ld), a.upsample), a.day_target),
                                               autograd::mse(disc->forward(disc_in(ln), a.upsample), a.night_target)),
                                 0.5f);
      autograd::backward(loss);
      l.disc = scalar(loss);
      if (!std::isfinite(l.disc))
        throw Error(c.name + ": the discriminator loss is " + fmt(l.disc) + " at iteration " + std::to_string(it) + "; stopped");
      const auto& dspec = a.own_optimizer ? a.optimizer : c.optimizer;
      dopt->step(scheduled_lr(dspec, it, per_epoch, total));
      sum_disc += l.disc, ++disc_n;
    } else {
      net->train();
      net->zero_grad();
      Var logits = run_model(*net, modality, in.day_rgb, in.day_thermal);
      Var day = autograd::cross_entropy(logits, in.day_labels, day_ce);
      Var loss = c.day_weight == 1 ? day : autograd::scale(day, c.day_weight);
      Var night, adv;
      if (teacher || disc) {
        Var logits_n = run_model(*net, modality, in.night_rgb, in.night_thermal);
        if (teacher) {
          ops::ArgmaxResult am;
          {
            autograd::NoGrad ng;
            am = ops::argmax_confidence(run_model(*teacher->net, teacher->spec.modality, in.night_rgb, in.night_thermal).value());
          }
          night = autograd::cross_entropy(logits_n, am.labels, night_ce, c.night_teacher.confidence_weighted ? am.confidence : Tensor{});
          loss = autograd::add(loss, autograd::scale(night, c.night_teacher.weight));
        }
        if (disc) {
          disc->freeze(true);
          adv = autograd::mse(disc->forward(disc_in(logits_n), a.upsample), a.day_target);
          loss = autograd::add(loss, autograd::scale(adv, a.lambda));
        }
      }
      autograd::backward(loss);
      l.total = scalar(loss), l.day = scalar(day);
      if (night.defined()) l.night = scalar(night);
      if (adv.defined()) l.adv = scalar(adv);
      if (!std::isfinite(l.total))
        throw Error(c.name + ": the segmentation loss is " + fmt(l.total) + " at iteration " + std::to_string(it) + " (day CE " +
                    fmt(l.day) + ", night CE " + fmt(l.night) + ", adversarial " + fmt(l.adv) + "); stopped");
      opt.step(lr);
      sum_total += l.total, sum_day += l.day, sum_night += l.night, sum_adv += l.adv, ++sum_n;
    }
    const int64_t done = it + 1;
    if (sum_n > 0 && (done % c.log_every == 0 || done == end)) {
      double mean = sum_total / double(sum_n);
      if (logged++ == 0) result.first_loss = mean;
      result.last_loss = mean;
      auto m = [&](double s, int64_t n) { return n > 0 && std::isfinite(s) ? fmt(s / double(n)) : std::string(); };
      append_csv(o.out / "metrics.csv", "iteration,epoch,lr,loss,day_ce,night_ce,adversarial,discriminator",
                 std::to_string(done) + "," + std::to_string(it / per_epoch) + "," + fmt(lr) + "," + m(sum_total, sum_n) + "," +
                     m(sum_day, sum_n) + "," + m(sum_night, sum_n) + "," + m(sum_adv, sum_n) + "," + m(sum_disc, disc_n));
      sum_total = sum_day = sum_night = sum_adv = sum_disc = 0;
      sum_n = disc_n = 0;
    }
    if (done % per_epoch == 0 && ((done / per_epoch) % c.eval_every_epochs == 0 || done == total)) {
      evaluate(done);
      save_latest(done);
      write_curves();
    } else if (done == end) {
      save_latest(done);
      write_curves();
    }
    bar.update(done, "loss " + fmt(result.last_loss));
  }
  bar.finish();
  if (start >= end && !test_day.empty()) result.last = evaluate_day_night(*net, modality, c.name, test_day, test_night, c.eval_training_mode);
  if (best_combined < 0 || !fs::exists(best_path)) {
    save_model(*net, c.model, best_path, {{"iteration", std::to_string(end)}});
    result.best = result.last;
  }
  result.iterations = end;
  result.best_checkpoint = best_path;
  result.latest_checkpoint = latest;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace heatnet::train
