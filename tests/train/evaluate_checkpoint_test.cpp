// `heatnet eval --checkpoint`: a network scored on the Freiburg test layout from its checkpoint,
// with the architecture from heatnet's metadata or, for a bare state dict, from --arch; both
// must give the same table, and bad input is one line.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "heatnet/nn/checkpoint.hpp"
#include "heatnet/train/evaluate.hpp"
#include "heatnet/train/model_io.hpp"
#include "support/run_command.hpp"
#include "train_fixture.hpp"

using namespace heatnet;

TEST_CASE("eval --checkpoint: metadata and --arch give the same scores, bad input one line") {
  auto dir = test::scratch("eval_checkpoint");
  train::ModelSpec spec;
  spec.preset = "heatnet-tiny";
  spec.modality = "rgbt";
  spec.init_seed = 7;
  auto net = train::build_model(spec);
  train::save_model(*net, spec, dir / "with_meta.safetensors");
  nn::save_checkpoint(*net, dir / "bare.safetensors");
  const auto test_root = test::tiny_world() / "freiburg" / "test";

  eval::ModelRow a = train::evaluate_checkpoint(dir / "with_meta.safetensors", test_root, "a", 0.125);
  eval::ModelRow b = train::evaluate_checkpoint(dir / "bare.safetensors", test_root, "b", 0.125, false, "heatnet-tiny", "rgbt");
  REQUIRE(std::isfinite(a.day.miou));
  REQUIRE(std::isfinite(a.night.miou));
  CHECK(a.day.miou == b.day.miou);
  CHECK(a.night.miou == b.night.miou);
  CHECK(a.combined.miou == b.combined.miou);
  CHECK_THROWS_WITH(train::evaluate_checkpoint(dir / "bare.safetensors", test_root, "c", 0.125),
                    Catch::Contains("no heatnet.model metadata"));

  const std::string heatnet = HEATNET_CLI;
  auto ok = test::run_command(heatnet + " eval --checkpoint " + (dir / "with_meta.safetensors").string() + " --data " +
                              test_root.string() + " --scale 0.125 --json " + (dir / "s.json").string());
  INFO(ok.output);
  REQUIRE(ok.status == 0);
  std::ifstream f(dir / "s.json");
  auto j = nlohmann::json::parse(f);
  CHECK(j["models"][0]["model"] == "with_meta");
  CHECK(j["models"][0]["night"]["miou"].get<double>() == Approx(a.night.miou));

  auto wrong = test::run_command(heatnet + " eval --checkpoint " + (dir / "bare.safetensors").string() + " --data " +
                                 test_root.string() + " --arch heatnet-r18 --scale 0.125");
  CHECK(wrong.status == 2);
  CHECK_THAT(wrong.output, Catch::Contains("bare.safetensors"));
  CHECK(std::count(wrong.output.begin(), wrong.output.end(), '\n') == 1);
  auto missing = test::run_command(heatnet + " eval --checkpoint " + (dir / "with_meta.safetensors").string() +
                                   " --data " + (dir / "nowhere").string());
  CHECK(missing.status == 2);
  CHECK(std::count(missing.output.begin(), missing.output.end(), '\n') == 1);
}
