// End to end through every layer: a small late-fusion HeatNet (every code path of the full
// one: bottlenecks, downsample and identity shortcuts, dilated blocks, pyramid pooling,
// upsampling blocks, dropout) produces full-resolution logits, every parameter receives a
// gradient, and a few Adam steps on one batch make the cross entropy actually fall.
#include <catch2/catch.hpp>

#include "heatnet/autograd/loss_functions.hpp"
#include "heatnet/nn/segmentation_net.hpp"
#include "heatnet/ops/optim.hpp"
#include "support/op_check.hpp"

using namespace heatnet;
using namespace heatnet::nn;
using autograd::Var;

static SegmentationConfig tiny_config() {
  SegmentationConfig c;
  c.backbone.width = 8;
  c.backbone.blocks = {1, 1, 2, 2};
  c.head.bottleneck = 32;
  c.head.up = {16, 8, 8};
  c.classes = 5;
  return c;
}

TEST_CASE("a tiny late-fusion HeatNet trains: logits at full size, every gradient, falling loss") {
  Init init;
  SegmentationNet net(tiny_config(), init);
  net.train();
  const int64_t h = 32, w = 48;
  Var rgb(Tensor::from<float>({2, 3, h, w}, test::random_floats(size_t(2 * 3 * h * w), 1)));
  Var thermal(Tensor::from<float>({2, 1, h, w}, test::random_floats(size_t(2 * h * w), 2)));
  std::vector<int32_t> lab(size_t(2 * h * w));
  for (size_t i = 0; i < lab.size(); ++i) lab[i] = int32_t((i % size_t(w)) * 5 / size_t(w));  // vertical stripes
  Tensor labels = Tensor::from<int32_t>({2, h, w}, lab);

  auto params = net.parameters();
  std::vector<ops::AdamState> states(params.size());
  ops::AdamOptions adam;
  adam.lr = 1e-2f;
  std::vector<float> losses;
  for (int step = 0; step < 12; ++step) {
    net.zero_grad();
    Var logits = net.forward(rgb, thermal);
    REQUIRE(logits.shape() == Shape{2, 5, h, w});
    Var loss = autograd::cross_entropy(logits, labels);
    autograd::backward(loss);
    losses.push_back(loss.value().to_vector<float>()[0]);
    if (step == 0)
      for (auto& [name, p] : net.named_parameters()) {
        INFO(name);
        REQUIRE(p->grad().defined());
      }
    for (size_t i = 0; i < params.size(); ++i) ops::adam_step(params[i]->value(), params[i]->grad(), states[i], adam);
  }
  std::string curve;
  for (float l : losses) curve += std::to_string(l) + " ";
  INFO("losses: " << curve);
  CHECK(losses.back() < 0.85f * losses.front());  // measured 1.61 -> 1.33 on lavapipe (deterministic)
  CHECK(net.named_buffers()[5].second->to_vector<int64_t>()[0] >= 8);  // num_batches_tracked of a BN
}

TEST_CASE("the discriminator scores 1/32 cells and can upsample to the input size") {
  Init init;
  FCDiscriminator d(5, init, 8);
  Var x(Tensor::from<float>({1, 5, 64, 32}, test::random_floats(5 * 64 * 32, 3)));
  CHECK(d.forward(x).shape() == Shape{1, 1, 2, 1});
  CHECK(d.forward(x, true).shape() == Shape{1, 1, 64, 32});
}

TEST_CASE("num_batches_tracked counts training forwards and continues from a loaded value") {
  Init init;
  BatchNorm2d bn(2, init);
  Var x(Tensor::from<float>({2, 2, 3, 3}, test::random_floats(36, 4)));
  bn.train();
  bn.forward(x);
  bn.forward(x);
  CHECK(bn.num_batches_tracked().to_vector<int64_t>()[0] == 2);
  StateDict state = bn.state_dict();
  state["num_batches_tracked"] = Tensor::from<int64_t>({}, std::vector<int64_t>{41});
  bn.load_state_dict(state);
  bn.forward(x);
  CHECK(bn.num_batches_tracked().to_vector<int64_t>()[0] == 42);
  bn.eval();
  bn.forward(x);
  CHECK(bn.num_batches_tracked().to_vector<int64_t>()[0] == 42);
}
