#include "heatnet/train/demo.hpp"

#include <chrono>
#include <cstdio>

#include "heatnet/error.hpp"
#include "heatnet/io/atomic_file.hpp"
#include "heatnet/synth/synth.hpp"
#include "heatnet/train/config.hpp"
#include "heatnet/train/pseudo_label.hpp"
#include "heatnet/train/trainer.hpp"

namespace heatnet::train {
namespace fs = std::filesystem;

namespace {

// How big the demo is: sized so that `small` finishes in under 30 minutes on two shared cores
// through lavapipe (about 0.75 s per iteration of the tiny networks at batch 2) and `tiny` in a
// few minutes (a test).
struct Plan {
  std::string synth, size;
  int frames_per_drive = 0, test_per_split = 0, vistas_train = 0;  // 0: the synth preset's
  double scale = 0.125;
  int batch = 2, teacher_epochs = 10, epochs = 10, max_iterations = 501, eval_every = 1;
  float lr = 1e-2f;
};

Plan plan_for(const std::string& preset) {
  // Both use the narrowest networks (pspnet-tiny, heatnet-tiny) at an eighth of the authors'
  // image size (crops 80x40, test windows 88x40): a heatnet-small step at 160x80 takes about
  // 3 CPU-seconds here, too slow for nine stages in 30 minutes. small differs by its data: 160
  // day + 160 night training frames, 60 Vistas frames and 16 + 16 test frames, against tiny's 12 + 12, 12, 6 + 6.
  Plan p;
  if (preset == "tiny") {
    // tiny's images with 12 frames a drive and 6 + 6 test frames: with tiny's 3 and 2 + 2 every
    // model stayed at the class prior and the night ordering could not show.
    p.synth = "tiny", p.size = "tiny", p.scale = 0.125;
    p.frames_per_drive = 12, p.test_per_split = 6, p.vistas_train = 12;
    p.batch = 2, p.teacher_epochs = 10, p.epochs = 8, p.eval_every = 8;
  } else if (preset == "small") {
    p.synth = "small", p.size = "tiny", p.scale = 0.125;
    p.batch = 2, p.teacher_epochs = 5, p.epochs = 3, p.max_iterations = 35, p.eval_every = 1;
  } else {
    throw UsageError("unknown demo preset '" + preset + "' (tiny or small)");
  }
  return p;
}

}  // namespace

DemoResult run_demo(const DemoOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const Plan p = plan_for(o.preset);
  if (fs::exists(o.out / "runs")) throw InputError(o.out.string() + ": already holds a demo (choose another --out or remove it)");
  const fs::path data = o.out / "data", runs = o.out / "runs", configs = o.out / "configs";
  DemoResult result;
  std::printf("demo %s seed %llu -> %s\n", o.preset.c_str(), (unsigned long long)o.seed, o.out.string().c_str());

  synth::SynthOptions so;
  so.out = data;
  so.preset = p.synth;
  so.seed = o.seed;
  so.frames_per_drive = p.frames_per_drive;
  so.test_per_split = p.test_per_split;
  so.vistas_train = p.vistas_train;
  auto st = synth::run_synth(so);
  std::printf("  synth: %d day + %d night train frames, %d + %d test, %d vistas in %.0f s\n", st.train_day, st.train_night, st.test_day,
              st.test_night, st.vistas, st.seconds);
  std::fflush(stdout);

  auto base = [&](const std::string& name, const std::string& family, const std::string& modality) {
    TrainConfig c;
    c.name = name;
    c.model.preset = family + "-" + p.size;
    c.model.modality = modality;
    c.model.init_seed = uint32_t(o.seed);
    // Networks this narrow learn too slowly with whole channels dropped, and the rotation
    // augmentation costs more iterations than the demo has.
    c.model.dropout_bottleneck = 0;
    c.model.dropout_up = 0;
    c.data.rotate_p = 0;
    c.optimizer.name = "adam";
    c.optimizer.lr = p.lr;
    c.optimizer.schedule = "poly";
    c.data.train_root = data / "freiburg" / "train";
    c.data.label_root = o.out / "labels" / "rgb_teacher";
    c.data.test_root = data / "freiburg" / "test";
    c.data.scale = p.scale;
    c.epochs = p.epochs;
    c.max_iterations_per_epoch = p.max_iterations;
    c.eval_every_epochs = p.eval_every;
    c.batch = p.batch;
    c.seed = o.seed;
    c.log_every = 5;
    return c;
  };
  // Each stage: its config written to configs/, read back, and trained from that file.
  auto train = [&](TrainConfig c, const std::string& row_name) {
    fs::path file = configs / (c.name + ".json");
    io::write_atomic(file, config_to_json(c));
    TrainConfig loaded = load_config(file);
    RunOptions ro;
    ro.out = runs / c.name;
    ro.progress = o.progress;
    RunResult r = run_training(loaded, ro);
    eval::ModelRow row = r.best;
    row.model = row_name;
    result.stages.push_back({c.name, r.first_loss, r.last_loss, r.seconds, r.iterations});
    std::printf("  %-16s %5lld it  %5.0f s  loss %.3f -> %.3f  mIoU day %.1f night %.1f combined %.1f\n", c.name.c_str(),
                (long long)r.iterations, r.seconds, r.first_loss, r.last_loss, 100 * row.day.miou, 100 * row.night.miou,
                100 * row.combined.miou);
    std::fflush(stdout);
    return std::make_pair(row, r.best_checkpoint);
  };

  // 1. RGB teacher M_D on labelled day RGB (Vistas layout, mapped to 13 classes).
  TrainConfig md = base("rgb_teacher", "pspnet", "rgb");
  md.data.source = "vistas";
  md.data.train_root = data / "vistas";
  md.data.label_root.clear();
  md.epochs = p.teacher_epochs;
  auto [md_row, md_ckpt] = train(md, "RGB teacher M_D");

  // 2. Pseudo-labels of the Freiburg day frames by M_D.
  PseudoLabelOptions pl;
  pl.checkpoint = md_ckpt;
  pl.train_root = data / "freiburg" / "train";
  pl.out = o.out / "labels" / "rgb_teacher";
  pl.scale = p.scale;
  pl.progress = o.progress;
  auto pls = pseudo_label(pl);
  std::printf("  pseudo-label     %5d frames %4.0f s\n", pls.frames, pls.seconds);

  // 3. Thermal teacher M_N (= ablation V1, T-only) on day thermal with M_D's labels.
  auto [mn_row, mn_ckpt] = train(base("thermal_teacher", "pspnet", "thermal"), "Thermal teacher M_N");
  eval::ModelRow v1 = mn_row;
  v1.model = "V1 T-only (= M_N)";
  result.rows = {md_row, mn_row, v1};

  // The ablation: V2 RGB, V3 RGB-T, V4 RGB + DA, V5 RGB-T + DA.
  if (o.ablation) {
    result.rows.push_back(train(base("v2_rgb", "pspnet", "rgb"), "V2 RGB").first);
    result.rows.push_back(train(base("v3_rgbt", "heatnet", "rgbt"), "V3 RGB-T").first);
    TrainConfig v4 = base("v4_rgb_da", "pspnet", "rgb");
    v4.adversarial.enabled = true;
    v4.epochs *= 2;  // discriminator and segmentation iterations alternate (the authors double the epochs)
    result.rows.push_back(train(v4, "V4 RGB+DA").first);
    TrainConfig v5 = base("v5_rgbt_da", "heatnet", "rgbt");
    v5.adversarial.enabled = true;
    v5.epochs *= 2;
    result.rows.push_back(train(v5, "V5 RGB-T+DA").first);
  }
  // V6 = HeatNet: stage 1 (day CE + confidence-weighted night CE to M_N), stage 2 (day CE + DA).
  TrainConfig s1 = base("v6_stage1", "heatnet", "rgbt");
  s1.night_teacher.checkpoint = mn_ckpt;
  auto [s1_row, s1_ckpt] = train(s1, "V6 stage 1");
  TrainConfig s2 = base("v6_stage2", "heatnet", "rgbt");
  s2.model.init_checkpoint = s1_ckpt;
  s2.adversarial.enabled = true;
  s2.epochs *= 2;
  auto [v6_row, v6_ckpt] = train(s2, "V6 RGB-T+DA+two-stage (HeatNet)");
  result.rows.push_back(v6_row);

  // Distillation: RGB-only, M_D's labels by day, the best RGB-T model's argmax at night.
  TrainConfig ds = base("distilled_rgb", "pspnet", "rgb");
  bool stage1_better = s1_row.combined.miou > v6_row.combined.miou;
  ds.night_teacher.checkpoint = stage1_better ? s1_ckpt : v6_ckpt;
  ds.night_teacher.confidence_weighted = false;
  ds.night_teacher.normalize = "counted";
  result.rows.push_back(train(ds, "HeatNet RGB-only (distilled)").first);

  result.table = eval::markdown_table(result.rows, eval::freiburg_protocol());
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  io::write_atomic(o.out / "table.md", result.table);
  io::write_atomic(o.out / "table.json", eval::json_report(result.rows, eval::freiburg_protocol()));
  return result;
}

}  // namespace heatnet::train
