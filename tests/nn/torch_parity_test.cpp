// heatnet against PyTorch: the golden files of tools/make_golden.py (tests/golden/<case>/)
// hold inputs, PyTorch's logits in eval-mode and train-mode batch norm (dropout off), and for
// heatnet-tiny the weights, every parameter gradient of a cross-entropy loss and the running
// statistics after the train-mode forward. heatnet-r50's weights come from the pattern both
// sides compute (pattern_weights.hpp). Measured errors are printed ("parity ...").
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "heatnet/autograd/loss_functions.hpp"
#include "heatnet/autograd/nn_functions.hpp"
#include "heatnet/io/npy.hpp"
#include "heatnet/io/safetensors.hpp"
#include "heatnet/nn/checkpoint.hpp"
#include "heatnet/nn/presets.hpp"
#include "pattern_weights.hpp"

using namespace heatnet;
using namespace heatnet::nn;
using autograd::Var;
namespace fs = std::filesystem;

namespace {

fs::path golden(const std::string& name) { return fs::path(HEATNET_SOURCE_DIR) / "tests" / "golden" / name; }

nlohmann::json manifest(const std::string& name) {
  std::ifstream in(golden(name) / "manifest.json");
  REQUIRE(in.good());
  return nlohmann::json::parse(in);
}

Tensor npy_tensor(const fs::path& path) {
  io::NpyArray a = io::read_npy(path);
  return Tensor::from<float>(Shape(a.shape.begin(), a.shape.end()), io::npy_as<float>(a, path));
}

double rel_l2(const std::vector<float>& got, const std::vector<float>& want) {
  REQUIRE(got.size() == want.size());
  double num = 0, den = 0;
  for (size_t i = 0; i < got.size(); ++i) {
    double d = double(got[i]) - double(want[i]);
    num += d * d;
    den += double(want[i]) * double(want[i]);
  }
  return std::sqrt(num / std::max(den, 1e-300));
}

double rel_l2(const Tensor& got, const Tensor& want) {
  REQUIRE(got.shape() == want.shape());
  return rel_l2(got.to_vector<float>(), want.to_vector<float>());
}

struct Case {
  std::string name;
  nlohmann::json m;
  std::unique_ptr<SegmentationNet> net;
  Var image, thermal;
};

Case load_case(const std::string& name) {
  Case c;
  c.name = name;
  c.m = manifest(name);
  Modality single = c.m["modality"] == "thermal" ? Modality::Thermal : Modality::Rgb;
  SegmentationConfig cfg = segmentation_preset(c.m["preset"].get<std::string>(), single, c.m["classes"].get<int64_t>());
  cfg.head.dropout_bottleneck = cfg.head.dropout_up = cfg.head.dropout_classifier = 0;  // train mode, no randomness
  Init init;
  c.net = std::make_unique<SegmentationNet>(cfg, init);
  if (c.m["weights"] == "file") load_checkpoint(*c.net, golden(name) / "weights.safetensors");
  else c.net->load_state_dict(test::pattern_state(*c.net));
  c.image = Var(npy_tensor(golden(name) / "image.npy"));
  if (c.m["thermal"].get<bool>()) c.thermal = Var(npy_tensor(golden(name) / "thermal.npy"));
  return c;
}

// Eval-mode then train-mode logits (the order make_golden.py ran them in).
void check_logits(Case& c) {
  {
    autograd::NoGrad no_grad;
    c.net->eval();
    double e = rel_l2(c.net->forward(c.image, c.thermal).value(), npy_tensor(golden(c.name) / "logits_eval.npy"));
    std::printf("parity %s logits eval-mode BN: rel L2 %.3g\n", c.name.c_str(), e);
    CHECK(e < 1e-4);
  }
  autograd::NoGrad no_grad;
  c.net->train();
  double e = rel_l2(c.net->forward(c.image, c.thermal).value(), npy_tensor(golden(c.name) / "logits_train.npy"));
  std::printf("parity %s logits train-mode BN: rel L2 %.3g\n", c.name.c_str(), e);
  CHECK(e < 1e-4);
}

}  // namespace

TEST_CASE("heatnet-tiny's logits match PyTorch's in eval and train mode") {
  Case c = load_case("heatnet-tiny");
  check_logits(c);
}

TEST_CASE("heatnet-tiny's parameter gradients and running statistics match PyTorch's") {
  Case c = load_case("heatnet-tiny");
  c.net->train();
  io::NpyArray lab = io::read_npy(golden(c.name) / "labels.npy");
  auto labels64 = io::npy_as<int64_t>(lab, golden(c.name) / "labels.npy");
  Tensor labels = Tensor::from<int32_t>(Shape(lab.shape.begin(), lab.shape.end()),
                                        std::vector<int32_t>(labels64.begin(), labels64.end()));
  Var logits = c.net->forward(c.image, c.thermal);
  Var loss = autograd::cross_entropy(logits, labels);
  autograd::backward(loss);
  double want_loss = c.m["loss_train"].get<double>();
  double got_loss = loss.value().to_vector<float>()[0];
  std::printf("parity %s cross entropy %.7g (PyTorch %.7g)\n", c.name.c_str(), got_loss, want_loss);
  CHECK(std::abs(got_loss - want_loss) < 1e-5 * std::abs(want_loss));

  io::SafetensorsFile grads = io::read_safetensors(golden(c.name) / "grads.safetensors");
  auto rms = [](const std::vector<float>& v) {
    double s = 0;
    for (float x : v) s += double(x) * double(x);
    return std::sqrt(s / double(std::max<size_t>(v.size(), 1)));
  };
  std::vector<float> all_got, all_want;
  for (auto& [name, stored] : grads.tensors) {
    auto v = stored.to_float();
    all_want.insert(all_want.end(), v.begin(), v.end());
  }
  const double overall = rms(all_want);
  all_want.clear();
  double worst = 0, worst_zero = 0;
  std::string worst_name;
  size_t checked = 0, zero = 0;
  for (auto& [name, p] : c.net->named_parameters()) {
    INFO(name);
    REQUIRE(grads.tensors.count(name));
    REQUIRE(p->grad().defined());
    auto got = p->grad().to_vector<float>();
    auto want = grads.tensors.at(name).to_float();
    if (rms(want) < 1e-9 * overall) {
      // Zero by construction: a conv bias right before a train-mode batch norm (the norm
      // removes any constant). Only rounding is left; relative error means nothing, so the
      // residue is measured against the gradients' overall scale.
      double r = rms(got) / overall;
      worst_zero = std::max(worst_zero, r);
      CHECK(r < 1e-5);
      ++zero;
    } else {
      double e = rel_l2(got, want);
      if (e > worst) worst = e, worst_name = name;
      CHECK(e < 1e-3);
      all_got.insert(all_got.end(), got.begin(), got.end());
      all_want.insert(all_want.end(), want.begin(), want.end());
    }
    ++checked;
  }
  CHECK(checked == grads.tensors.size());
  CHECK(zero <= 3);  // up_1..3.conv.0.bias
  std::printf("parity %s gradients of %zu parameters: rel L2 overall %.3g, worst %.3g (%s); %zu zero by construction, "
              "residue %.3g of the gradients' RMS\n",
              c.name.c_str(), checked, rel_l2(all_got, all_want), worst, worst_name.c_str(), zero, worst_zero);

  io::SafetensorsFile running = io::read_safetensors(golden(c.name) / "running_after_train.safetensors");
  double worst_running = 0;
  for (auto& [name, b] : c.net->named_buffers()) {
    if (!running.tensors.count(name)) continue;
    worst_running = std::max(worst_running, rel_l2(b->to_vector<float>(), running.tensors.at(name).to_float()));
  }
  std::printf("parity %s running statistics after one train-mode forward: worst rel L2 %.3g\n", c.name.c_str(),
              worst_running);
  CHECK(worst_running < 1e-4);
}

TEST_CASE("heatnet-r50 (pattern weights, 1x64x64) matches PyTorch in eval and train mode") {
  Case c = load_case("heatnet-r50");
  REQUIRE(c.net->learnable_parameter_count() == 54361040);
  check_logits(c);
}

TEST_CASE("early fusion (4-channel stem) and a thermal-only PSPNet match PyTorch") {
  for (const char* name : {"heatnet-early-tiny", "pspnet-tiny-thermal"}) {
    Case c = load_case(name);
    INFO(name);
    check_logits(c);
  }
}

TEST_CASE("the paper's PSPNet head (pspnet-zhao-tiny) and its auxiliary logits match PyTorch") {
  Case c = load_case("pspnet-zhao-tiny");
  REQUIRE(c.m["zhao"].get<bool>());
  autograd::NoGrad no_grad;
  for (bool train : {false, true}) {
    c.net->train(train);
    Var aux;
    Var out = c.net->forward(c.image, c.thermal, &aux);
    REQUIRE(aux.defined());
    const char* mode = train ? "train" : "eval";
    double e = rel_l2(out.value(), npy_tensor(golden(c.name) / (std::string("logits_") + mode + ".npy")));
    double ea = rel_l2(aux.value(), npy_tensor(golden(c.name) / (std::string("aux_") + mode + ".npy")));
    std::printf("parity %s %s-mode BN: logits rel L2 %.3g, aux logits %.3g\n", c.name.c_str(), mode, e, ea);
    CHECK(e < 1e-4);
    CHECK(ea < 1e-4);
  }
}

TEST_CASE("pspnet-zhao-tiny trains on the paper's loss: CE + 0.4 CE(aux) as PyTorch, a gradient for every parameter") {
  Case c = load_case("pspnet-zhao-tiny");
  io::NpyArray lab = io::read_npy(golden(c.name) / "labels.npy");
  auto labels64 = io::npy_as<int64_t>(lab, golden(c.name) / "labels.npy");
  Tensor labels = Tensor::from<int32_t>(Shape(lab.shape.begin(), lab.shape.end()),
                                        std::vector<int32_t>(labels64.begin(), labels64.end()));
  c.net->train();
  Var aux;
  Var out = c.net->forward(c.image, c.thermal, &aux);
  Var loss = autograd::add(autograd::cross_entropy(out, labels),
                           autograd::scale(autograd::cross_entropy(aux, labels), c.net->config.head.aux_weight));
  autograd::backward(loss);
  double got = loss.value().to_vector<float>()[0], want = c.m["loss_train"].get<double>();
  std::printf("parity %s CE + 0.4 CE(aux) %.7g (PyTorch %.7g)\n", c.name.c_str(), got, want);
  CHECK(std::abs(got - want) < 1e-5 * want);
  for (auto& [name, p] : c.net->named_parameters()) {
    INFO(name);
    CHECK(p->grad().defined());
  }
}

TEST_CASE("the weight pattern is the one NumPy computes") {
  // tools/heatnet_torch.py: hex(_fnv1a64("a.weight")), pattern_uniform("a.weight", 4)
  uint64_t h = test::fnv1a64("a.weight");
  CHECK(h == 0xde73ae9d17c13f4eull);
  const float want[] = {0.34106361865997314f, 0.4972721338272095f, -0.56074059009552f, 0.009362220764160156f};
  for (uint64_t i = 0; i < 4; ++i) CHECK(test::pattern_uniform(h, i) == want[i]);
}
