// Configs: defaults are the authors' values, every key round-trips, and bad configs stop with
// one line naming the key or file before any work.
#include <catch2/catch.hpp>

#include <fstream>

#include "heatnet/error.hpp"
#include "heatnet/train/config.hpp"
#include "heatnet/train/model_io.hpp"
#include "heatnet/train/optimizer.hpp"
#include "heatnet/train/trainer.hpp"
#include "support/run_command.hpp"
#include "train_fixture.hpp"

using namespace heatnet;
using namespace heatnet::train;

static std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

TEST_CASE("config defaults are the authors' settings and the resolved JSON reads back identically") {
  TrainConfig c = parse_config(R"({"data": {"train_root": "/x"}})", "t.json");
  CHECK(c.optimizer.name == "rmsprop");
  CHECK(c.optimizer.lr == Approx(1e-4));
  CHECK(c.optimizer.schedule == "step");
  CHECK(c.optimizer.step_epochs == 30);
  CHECK(c.optimizer.gamma == Approx(0.5));
  CHECK(c.max_iterations_per_epoch == 501);
  CHECK(c.batch == 8);
  CHECK(c.adversarial.lambda == Approx(0.01));
  CHECK(c.adversarial.day_target == 1);
  CHECK(c.adversarial.night_target == 0);
  CHECK(c.model.preset == "heatnet-r50");
  CHECK_FALSE(c.eval_training_mode);
  std::string j = config_to_json(c);
  CHECK(config_to_json(parse_config(j, "again.json")) == j);
}

TEST_CASE("the step schedule halves every 30 epochs and poly falls to zero") {
  OptimSpec o;
  CHECK(scheduled_lr(o, 0, 501, 100 * 501) == Approx(1e-4));
  CHECK(scheduled_lr(o, 30 * 501 - 1, 501, 100 * 501) == Approx(1e-4));
  CHECK(scheduled_lr(o, 30 * 501, 501, 100 * 501) == Approx(5e-5));
  CHECK(scheduled_lr(o, 61 * 501, 501, 100 * 501) == Approx(2.5e-5));
  o.schedule = "poly";
  CHECK(scheduled_lr(o, 50, 10, 100) == Approx(1e-4 * std::pow(0.5, 0.9)));
  CHECK(scheduled_lr(o, 100, 10, 100) == 0);
}

TEST_CASE("bad configs name the key") {
  auto msg = [](const std::string& text) { return message_of([&] { parse_config(text, "bad.json"); }); };
  CHECK(msg(R"({"data": {"train_root": "/x"}, "model": {"presett": "heatnet-r50"}})") == "bad.json: model.presett is not a known key");
  CHECK(msg(R"({"data": {"train_root": "/x"}, "epochs": "ten"})") == "bad.json: epochs must be an integer");
  CHECK(msg(R"({"data": {"train_root": "/x"}, "optimizer": {"lr": true}})") == "bad.json: optimizer.lr must be a number");
  CHECK(msg(R"({"data": {"train_root": "/x"}, "optimizer": {"name": "lbfgs"}})").find("optimizer.name must be one of") !=
        std::string::npos);
  CHECK(msg(R"({"data": {"train_root": "/x"}, "model": {"preset": "heatnet-r51"}})").find("model.preset") != std::string::npos);
  CHECK(msg(R"({"data": {"train_root": "/x"}, "model": {"preset": "pspnet-r50", "modality": "rgbt"}})").find("model.preset") !=
        std::string::npos);
  CHECK(msg(R"({"model": {}})") == "bad.json: data.train_root is required");
  CHECK(msg(R"({"data": {"train_root": "/x"}, "adversarial": {"optimizer": {"betas": 1}}})") ==
        "bad.json: adversarial.optimizer.betas is not a known key");
  CHECK(msg("{not json").find("bad.json: not valid JSON") == 0);
  CHECK(msg(R"({"data": {"train_root": "/x"}, "epochs": 0})") == "bad.json: epochs must be at least 1");
}

TEST_CASE("a missing data folder or checkpoint, or a checkpoint of another architecture, stops before training") {
  auto dir = test::scratch("bad_inputs");
  TrainConfig c = parse_config(R"({"data": {"train_root": "nowhere"}})", "c.json", dir);
  RunOptions o;
  o.out = dir / "run";
  CHECK(message_of([&] { run_training(c, o); }) == (dir / "nowhere").string() + ": folder not found (data.train_root)");

  c.data.train_root = dir;
  c.night_teacher.checkpoint = dir / "teacher.safetensors";
  CHECK(message_of([&] { run_training(c, o); }) == (dir / "teacher.safetensors").string() + ": file not found (night_teacher.checkpoint)");

  ModelSpec other;
  other.preset = "pspnet-tiny";
  other.modality = "rgb";
  auto net = build_model(other);
  save_model(*net, other, dir / "other.safetensors");
  c.night_teacher.checkpoint.clear();
  c.model.preset = "heatnet-tiny";
  c.model.init_checkpoint = dir / "other.safetensors";
  std::string m = message_of([&] { run_training(c, o); });
  CHECK(m.find((dir / "other.safetensors").string() + ": not a checkpoint of heatnet-tiny: ") == 0);
  CHECK(m.find('\n') == std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir / "run"));  // no work was done
}

TEST_CASE("heatnet train and pseudo-label: a bad config or checkpoint is exit 2 with one line") {
  auto dir = test::scratch("cli");
  {
    std::ofstream(dir / "bad.json") << R"({"data": {"train_root": "/x"}, "batchsize": 4})";
  }
  auto r = test::run_command(std::string(HEATNET_CLI) + " train --config " + (dir / "bad.json").string() + " --out " + (dir / "run").string());
  CHECK(r.status == 2);
  CHECK(r.output == "heatnet: error: " + (dir / "bad.json").string() + ": batchsize is not a known key\n");
  auto p = test::run_command(std::string(HEATNET_CLI) + " pseudo-label --checkpoint " + (dir / "none.safetensors").string() + " --data " +
                             dir.string() + " --out " + (dir / "labels").string());
  CHECK(p.status == 2);
  CHECK(p.output == "heatnet: error: " + (dir / "none.safetensors").string() + ": checkpoint not found\n");
  CHECK(test::run_command(std::string(HEATNET_CLI) + " demo --help").status == 0);
}
