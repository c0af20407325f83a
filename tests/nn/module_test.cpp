// Module bookkeeping: dotted names, modes, freezing, counts, state dicts and checkpoints.
#include <catch2/catch.hpp>

#include <filesystem>

#include "heatnet/error.hpp"
#include "heatnet/io/safetensors.hpp"
#include "heatnet/nn/checkpoint.hpp"
#include "heatnet/nn/module.hpp"

using namespace heatnet;
using namespace heatnet::nn;
using Catch::Matchers::Contains;

namespace {

struct TinyNorm : Module {
  TinyNorm(int64_t c) {
    register_parameter("weight", Tensor::full({c}, 1.0f));
    register_parameter("bias", Tensor::zeros({c}));
    register_buffer("running_mean", Tensor::zeros({c}));
    register_buffer("num_batches_tracked", Tensor::zeros({}, DType::I64));
  }
};

struct TinyBlock : Module {
  TinyBlock() {
    register_parameter("weight", Tensor::full({4, 2, 3, 3}, 0.5f));
    bn = register_module("bn1", std::make_shared<TinyNorm>(4));
  }
  std::shared_ptr<TinyNorm> bn;
};

struct TinyNet : Module {
  TinyNet() {
    conv = register_module("conv1", std::make_shared<TinyBlock>());
    head = register_module("head", std::make_shared<TinyNorm>(3));
  }
  std::shared_ptr<TinyBlock> conv;
  std::shared_ptr<TinyNorm> head;
};

}  // namespace

TEST_CASE("parameters and buffers carry PyTorch-style dotted names in registration order") {
  TinyNet net;
  std::vector<std::string> names;
  for (auto& [n, p] : net.named_parameters()) names.push_back(n);
  CHECK(names == std::vector<std::string>{"conv1.weight", "conv1.bn1.weight", "conv1.bn1.bias", "head.weight", "head.bias"});
  std::vector<std::string> buffers;
  for (auto& [n, b] : net.named_buffers()) buffers.push_back(n);
  CHECK(buffers == std::vector<std::string>{"conv1.bn1.running_mean", "conv1.bn1.num_batches_tracked",
                                            "head.running_mean", "head.num_batches_tracked"});
  CHECK(net.parameter_count() == 72 + 8 + 6);
}

TEST_CASE("train/eval reach the whole tree, freezing removes parameters from the learnable count") {
  TinyNet net;
  net.eval();
  CHECK_FALSE(net.conv->bn->training());
  net.train();
  CHECK(net.head->training());
  CHECK(net.learnable_parameter_count() == 86);
  net.head->freeze();
  CHECK(net.learnable_parameter_count() == 80);
  net.head->freeze(false);
  CHECK(net.learnable_parameter_count() == 86);
}

TEST_CASE("a checkpoint round trips, with prefixes and integer buffers") {
  TinyNet a, b;
  a.conv->bn->named_parameters()[0].second->set_value(Tensor::from<float>({4}, std::vector<float>{1, 2, 3, 4}));
  *a.named_buffers()[1].second = Tensor::from<int64_t>({}, std::vector<int64_t>{42});
  auto path = std::filesystem::temp_directory_path() / "heatnet_module_test.safetensors";
  save_checkpoint(a, path, {{"arch", "tiny"}});
  auto report = load_checkpoint(b, path);
  CHECK(report.clean());
  CHECK(b.conv->bn->named_parameters()[0].second->value().to_vector<float>() == std::vector<float>{1, 2, 3, 4});
  CHECK(b.named_buffers()[1].second->to_vector<int64_t>() == std::vector<int64_t>{42});

  // The same file under the prefixes DataParallel and the authors' code add.
  io::SafetensorsFile f = io::read_safetensors(path);
  io::SafetensorsFile prefixed;
  for (auto& [k, v] : f.tensors) prefixed.tensors["module.trgb_segnet." + k] = v;
  io::write_safetensors(path, prefixed);
  TinyNet c;
  CHECK(load_checkpoint(c, path).clean());
  CHECK(c.conv->bn->named_parameters()[0].second->value().to_vector<float>() == std::vector<float>{1, 2, 3, 4});
  std::filesystem::remove(path);
}

TEST_CASE("strict loading lists every missing, unexpected and mis-shaped key and changes nothing") {
  TinyNet net;
  StateDict state = net.state_dict();
  state.erase("head.bias");
  state.erase("conv1.weight");
  state["extra.weight"] = Tensor::zeros({1});
  state["head.weight"] = Tensor::zeros({5});
  state["conv1.bn1.bias"] = Tensor::full({4}, 9.0f);
  REQUIRE_THROWS_WITH(net.load_state_dict(state, true, "w.safetensors"),
                      Contains("w.safetensors") && Contains("2 missing (conv1.weight, head.bias)") &&
                          Contains("1 unexpected (extra.weight)") && Contains("1 mis-shaped (head.weight"));
  CHECK(net.conv->bn->named_parameters()[1].second->value().to_vector<float>() == std::vector<float>(4, 0.0f));
  auto report = net.load_state_dict(state, false);
  CHECK(report.missing.size() == 2);
  CHECK(net.conv->bn->named_parameters()[1].second->value().to_vector<float>() == std::vector<float>(4, 9.0f));
}
