// tools/convert_checkpoint.py against PyTorch itself (Debian's python3-torch, run by
// /usr/bin/python3): a state dict saved by torch.save reaches heatnet's safetensors reader
// exactly, and a heatnet file converted back loads in PyTorch with the same values.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "heatnet/io/safetensors.hpp"
#include "support/run_command.hpp"

using namespace heatnet;
using heatnet::test::run_command;
namespace fs = std::filesystem;

static const std::string kPython = "/usr/bin/python3 ";
static const std::string kTool = std::string(HEATNET_SOURCE_DIR) + "/tools/convert_checkpoint.py";

TEST_CASE("a torch.save state dict converts to safetensors with every dtype intact") {
  fs::path dir = fs::temp_directory_path() / "heatnet_convert_test";
  fs::create_directories(dir);
  std::string script = R"(
import torch
sd = {
  'module.trgb_segnet.feats.conv1.weight': torch.arange(24, dtype=torch.float32).reshape(2, 3, 2, 2) / 8,
  'half': torch.tensor([1.0, -2.0, 65504.0], dtype=torch.float16),
  'brain': torch.tensor([1.0, -0.5], dtype=torch.bfloat16),
  'bn.num_batches_tracked': torch.tensor(123456789012, dtype=torch.int64),
}
torch.save({'state_dict': sd, 'epoch': 7}, ')" + (dir / "ckpt.pth").string() + R"(')
)";
  std::ofstream(dir / "make.py") << script;
  auto made = run_command(kPython + (dir / "make.py").string());
  INFO(made.output);
  REQUIRE(made.status == 0);
  auto conv = run_command(kPython + kTool + " to-safetensors " + (dir / "ckpt.pth").string() + " " +
                          (dir / "ckpt.safetensors").string());
  INFO(conv.output);
  REQUIRE(conv.status == 0);
  io::SafetensorsFile f = io::read_safetensors(dir / "ckpt.safetensors");
  REQUIRE(f.tensors.size() == 4);
  auto w = f.tensors.at("module.trgb_segnet.feats.conv1.weight");
  CHECK(w.shape == std::vector<int64_t>{2, 3, 2, 2});
  auto wv = w.to_float();
  for (int i = 0; i < 24; ++i) REQUIRE(wv[size_t(i)] == float(i) / 8);
  CHECK(f.tensors.at("half").to_float() == std::vector<float>{1.0f, -2.0f, 65504.0f});
  CHECK(f.tensors.at("brain").to_float() == std::vector<float>{1.0f, -0.5f});
  CHECK(f.tensors.at("bn.num_batches_tracked").to_int64() == std::vector<int64_t>{123456789012ll});
  CHECK(f.tensors.at("bn.num_batches_tracked").shape.empty());
  fs::remove_all(dir);
}

TEST_CASE("a heatnet safetensors file converts back and loads in PyTorch") {
  fs::path dir = fs::temp_directory_path() / "heatnet_convert_back_test";
  fs::create_directories(dir);
  io::SafetensorsFile f;
  f.tensors["layer1.0.conv1.weight"] = io::StoredTensor::from_float({2, 2}, {0.25f, -1.5f, 3.0f, 1e-20f});
  f.tensors["bn1.num_batches_tracked"] = io::StoredTensor::from_int64({}, {5});
  io::write_safetensors(dir / "w.safetensors", f);
  auto conv = run_command(kPython + kTool + " to-torch " + (dir / "w.safetensors").string() + " " +
                          (dir / "w.pth").string());
  INFO(conv.output);
  REQUIRE(conv.status == 0);
  std::string check = R"(
import torch, sys
sd = torch.load(')" + (dir / "w.pth").string() + R"(')
w = sd['layer1.0.conv1.weight']
ok = w.dtype == torch.float32 and tuple(w.shape) == (2, 2)
ok = ok and w.flatten().tolist() == torch.tensor([0.25, -1.5, 3.0, 1e-20]).tolist()
ok = ok and sd['bn1.num_batches_tracked'].item() == 5 and sd['bn1.num_batches_tracked'].dtype == torch.int64
sys.exit(0 if ok else 1)
)";
  std::ofstream(dir / "check.py") << check;
  auto r = run_command(kPython + (dir / "check.py").string());
  INFO(r.output);
  CHECK(r.status == 0);
  auto bad = run_command(kPython + kTool + " to-torch /nonexistent.safetensors " + (dir / "x.pth").string());
  CHECK(bad.status != 0);
  fs::remove_all(dir);
}
