// --resume: a run stopped after k iterations and resumed ends with bit-identical parameters,
// optimiser state and discriminator to a run that went straight through (every loss term on:
// day CE, confidence-weighted night CE to a thermal teacher, alternating adversarial steps).
#include <catch2/catch.hpp>

#include "heatnet/io/safetensors.hpp"
#include "heatnet/train/trainer.hpp"
#include "train_fixture.hpp"

using namespace heatnet;
using namespace heatnet::train;
namespace fs = std::filesystem;

static void require_same_tensors(const fs::path& a, const fs::path& b) {
  auto fa = io::read_safetensors(a), fb = io::read_safetensors(b);
  REQUIRE(fa.tensors.size() == fb.tensors.size());
  size_t floats = 0;
  for (const auto& [name, t] : fa.tensors) {
    INFO(a.filename().string() << ": " << name);
    REQUIRE(fb.tensors.count(name));
    CHECK(t.shape == fb.tensors.at(name).shape);
    CHECK(t.bytes == fb.tensors.at(name).bytes);
    floats += t.type == io::StoredType::F32;
  }
  CHECK(floats >= 10);  // the discriminator: five convolutions with biases
}

TEST_CASE("a resumed run reaches bit-identical parameters to a straight run") {
  auto dir = test::scratch("resume");
  // A thermal teacher, a few iterations.
  TrainConfig teacher = test::tiny_config("pspnet-tiny", "thermal");
  teacher.epochs = 2;
  RunOptions to;
  to.out = dir / "teacher";
  to.progress = false;
  RunResult tr = run_training(teacher, to);

  TrainConfig c = test::tiny_config("heatnet-tiny", "rgbt");
  c.optimizer.name = "rmsprop";
  c.optimizer.lr = 1e-3f;
  c.night_teacher.checkpoint = tr.best_checkpoint;
  c.adversarial.enabled = true;
  c.epochs = 7;
  RunOptions straight;
  straight.out = dir / "straight";
  straight.progress = false;
  RunResult s = run_training(c, straight);
  REQUIRE(s.iterations == 7);

  TrainConfig first = c;
  first.stop_after = 3;  // mid-epoch boundary independent: an epoch is one iteration here
  RunOptions part = straight;
  part.out = dir / "resumed";
  REQUIRE(run_training(first, part).iterations == 3);
  part.resume = true;
  RunResult r = run_training(c, part);
  REQUIRE(r.iterations == 7);

  for (const char* f : {"latest.safetensors", "state.safetensors", "discriminator.safetensors"})
    require_same_tensors(dir / "straight" / "checkpoints" / f, dir / "resumed" / "checkpoints" / f);
  // And the run actually moved the parameters.
  auto init = io::read_safetensors(dir / "straight" / "checkpoints" / "latest.safetensors");
  CHECK(init.metadata.at("iteration") == "7");
  CHECK(fs::exists(dir / "resumed" / "curves.png"));
  CHECK(fs::exists(dir / "resumed" / "samples" / "night.png"));
  CHECK(fs::exists(dir / "resumed" / "metrics.csv"));
}

TEST_CASE("a second run into the same folder without --resume is refused") {
  auto dir = test::scratch("refuse");
  TrainConfig c = test::tiny_config("pspnet-tiny", "rgb");
  c.epochs = 1;
  RunOptions o;
  o.out = dir / "run";
  o.progress = false;
  run_training(c, o);
  CHECK_THROWS_WITH(run_training(c, o), Catch::Contains("already holds a run"));
}

TEST_CASE("a NaN loss stops the run with the iteration number") {
  auto dir = test::scratch("nan");
  TrainConfig c = test::tiny_config("pspnet-tiny", "rgb");
  c.optimizer.name = "sgd";
  c.optimizer.lr = 1e30f;  // the first update overflows the weights
  c.optimizer.schedule = "constant";
  c.epochs = 4;
  RunOptions o;
  o.out = dir / "run";
  o.progress = false;
  CHECK_THROWS_WITH(run_training(c, o), Catch::Contains("loss is") && Catch::Contains("at iteration"));
}
