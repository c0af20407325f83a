// Checkpoints cross between PyTorch and heatnet both ways, for the authors' full networks: a
// state dict PyTorch writes for their late-fusion model (trgb_segnet + critics.0, wrapped in
// DataParallel's "module.") loads strictly into heatnet-r50 and fcdisc, and what heatnet
// writes loads strictly back into PyTorch with every value unchanged. Needs Debian's
// python3-torch (/usr/bin/python3); without it the test says SKIP and checks nothing.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "heatnet/nn/checkpoint.hpp"
#include "heatnet/nn/presets.hpp"
#include "io/temp_dir.hpp"
#include "support/run_command.hpp"

using namespace heatnet;
using namespace heatnet::nn;
using heatnet::test::run_command;
namespace fs = std::filesystem;

static const std::string kPython = "/usr/bin/python3 ";
static const std::string kTools = std::string(HEATNET_SOURCE_DIR) + "/tools";

static bool torch_available() { return run_command(kPython + "-c 'import torch'").status == 0; }

TEST_CASE("the authors' PyTorch state dict loads into heatnet-r50 and heatnet's loads back strictly") {
  if (!torch_available()) {
    WARN("SKIP: /usr/bin/python3 cannot import torch (install python3-torch); interop not checked");
    return;
  }
  test::TempDir tmp("interop");  // per run: parallel runs of the suite must not share it
  const fs::path& dir = tmp.path;
  std::string d = dir.string();
  // PyTorch's own initialisation, running statistics and batch counters made non-default so
  // buffers are checked too.
  std::ofstream(dir / "make.py") << "import sys, torch\nsys.path.insert(0, '" << kTools << "')\n" << R"(
import heatnet_torch as ht
torch.manual_seed(0)
m = ht.AuthorsModel(ht.preset('heatnet-r50'))
for k, v in m.state_dict().items():
    if k.endswith('running_mean'): v.normal_()
    if k.endswith('running_var'): v.uniform_(0.5, 2)
    if k.endswith('num_batches_tracked'): v.fill_(1234)
sd = {'module.' + k: v for k, v in m.state_dict().items()}
torch.save({'state_dict': sd, 'epoch': 3}, sys.argv[1])
print(len(sd), 'entries')
)";
  auto made = run_command(kPython + d + "/make.py " + d + "/authors.pth");
  INFO(made.output);
  REQUIRE(made.status == 0);
  CHECK(made.output.find("498 entries") != std::string::npos);
  auto conv = run_command(kPython + kTools + "/convert_checkpoint.py to-safetensors " + d + "/authors.pth " + d +
                          "/authors.safetensors");
  INFO(conv.output);
  REQUIRE(conv.status == 0);

  Init init;
  SegmentationNet net(segmentation_preset("heatnet-r50"), init);
  FCDiscriminator critic(13, init);
  auto seg_report = load_checkpoint(net, dir / "authors.safetensors", true, "trgb_segnet.");
  auto critic_report = load_checkpoint(critic, dir / "authors.safetensors", true, "critics.0.");
  CHECK(seg_report.clean());
  CHECK(critic_report.clean());
  CHECK(net.state_dict().size() == 488);
  CHECK(critic.state_dict().size() == 10);
  CHECK(net.state_dict().at("feats.bn1.num_batches_tracked").to_vector<int64_t>()[0] == 1234);
  // Without the part, the other network's entries are unexpected: a strict load says so.
  CHECK_THROWS_WITH(load_checkpoint(critic, dir / "authors.safetensors"), Catch::Contains("unexpected"));

  save_checkpoint(net, dir / "seg.safetensors");
  save_checkpoint(critic, dir / "critic.safetensors");
  for (const char* f : {"seg", "critic"}) {
    auto back = run_command(kPython + kTools + "/convert_checkpoint.py to-torch " + d + "/" + f + ".safetensors " + d +
                            "/" + f + ".pth");
    INFO(back.output);
    REQUIRE(back.status == 0);
  }
  std::ofstream(dir / "check.py") << "import sys, torch\nsys.path.insert(0, '" << kTools << "')\n" << R"(
import heatnet_torch as ht
orig = torch.load(sys.argv[1])['state_dict']
seg, critic = torch.load(sys.argv[2]), torch.load(sys.argv[3])
m = ht.AuthorsModel(ht.preset('heatnet-r50'))
m.trgb_segnet.load_state_dict(seg, strict=True)
m.critics[0].load_state_dict(critic, strict=True)
bad = [k for k, v in m.state_dict().items() if not torch.equal(v, orig['module.' + k])]
print('differ:', bad[:5], len(bad))
sys.exit(1 if bad else 0)
)";
  auto check = run_command(kPython + d + "/check.py " + d + "/authors.pth " + d + "/seg.pth " + d + "/critic.pth");
  INFO(check.output);
  CHECK(check.status == 0);
  fs::remove_all(dir);
}
