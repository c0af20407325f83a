// heatnet bench train: time per training step of a segmentation network on random data.
#include "bench_train.hpp"

#include <cstdio>
#include <random>

#include "bench_timing.hpp"
#include "heatnet/autograd/loss_functions.hpp"
#include "heatnet/train/model_io.hpp"
#include "heatnet/train/optimizer.hpp"

namespace heatnet::cli {

namespace {

struct Case {
  std::string preset;
  int batch, height, width;
};

void time_case(const Case& k, int steps) {
  train::ModelSpec spec;
  spec.preset = k.preset;
  spec.modality = train::default_modality(k.preset);
  auto net = train::build_model(spec);
  net->train();
  train::OptimSpec os;
  train::Optimizer opt(os, *net);
  std::mt19937 rng(1);
  std::normal_distribution<float> nd;
  const int64_t n = k.batch, h = k.height, w = k.width;
  std::vector<float> rgb(size_t(n * 3 * h * w)), th(size_t(n * h * w));
  for (auto& v : rgb) v = nd(rng);
  for (auto& v : th) v = nd(rng);
  std::vector<int32_t> lab(size_t(n * h * w));
  for (size_t i = 0; i < lab.size(); ++i) lab[i] = int32_t((i / 7) % 13);
  autograd::Var r(Tensor::from<float>({n, 3, h, w}, rgb)), t(Tensor::from<float>({n, 1, h, w}, th));
  Tensor labels = Tensor::from<int32_t>({n, h, w}, lab);
  auto step = [&] {
    net->zero_grad();
    autograd::Var loss = autograd::cross_entropy(train::run_model(*net, spec.modality, r, t), labels);
    autograd::backward(loss);
    opt.step(1e-4);
    (void)loss.value().to_vector<float>();
  };
  Timing best = best_seconds(steps, step);
  std::printf("%-14s batch %d %dx%d: %.3f s/step wall, %.3f s CPU (best of %d after a warm-up)\n", k.preset.c_str(), k.batch, k.height,
              k.width, best.wall, best.cpu, steps);
  std::fflush(stdout);
}

}  // namespace

void add_bench_train(CLI::App& bench) {
  auto* cmd = bench.add_subcommand("train", "Seconds per training step (forward, CE, backward, RMSprop)");
  cmd->footer("Default: heatnet-r50 at batch 8, 320x640 (the authors' setting), then the demo's network\n"
              "(heatnet-tiny at batch 2, 40x80). Compare with tools/bench_torch_train.py.");
  auto preset = std::make_shared<std::string>();
  auto batch = std::make_shared<int>(8), height = std::make_shared<int>(320), width = std::make_shared<int>(640);
  auto steps = std::make_shared<int>(2);
  auto skip_demo = std::make_shared<bool>(false);
  cmd->add_option("--preset", *preset, "Architecture (default heatnet-r50)");
  cmd->add_option("--batch", *batch, "Batch (default 8)")->check(CLI::PositiveNumber);
  cmd->add_option("--height", *height, "Input height (default 320)")->check(CLI::PositiveNumber);
  cmd->add_option("--width", *width, "Input width (default 640)")->check(CLI::PositiveNumber);
  cmd->add_option("--steps", *steps, "Timed steps after the warm-up (default 2)")->check(CLI::PositiveNumber);
  cmd->add_flag("--no-demo", *skip_demo, "Skip the demo network");
  cmd->callback([=] {
    time_case({preset->empty() ? "heatnet-r50" : *preset, *batch, *height, *width}, *steps);
    if (!*skip_demo) time_case({"heatnet-tiny", 2, 40, 80}, *steps);
  });
}

}  // namespace heatnet::cli
