#!/usr/bin/python3
"""PyTorch CPU time per training step of the networks `heatnet bench train` measures, for a ratio.

    MALLOC_TRIM_THRESHOLD_=4294967296 MALLOC_TOP_PAD_=268435456 MALLOC_MMAP_THRESHOLD_=33554432 \
        tools/bench_torch_train.py [--threads 2] [--steps 2]

Debian's python3-torch (no torchvision needed). The network is the authors' late-fusion HeatNet
(REFERENCE.md): ResNet bottlenecks at output stride 8 (block 0 of layer3/4 not dilated), thermal
stem + layer1 + layer2 replicated, the Lextal PSP head with three upsampling blocks, written here
so that the narrow presets (width, blocks, head channels) match heatnet's. One step = forward of
an RGB-T batch, cross entropy, backward, RMSprop lr 1e-4. For a fair figure use OpenBLAS, two
threads and the malloc settings above (see REFERENCE.md).
"""
import argparse
import time

import torch
import torch.nn as nn
import torch.nn.functional as F

PRESETS = {  # width, blocks, bottleneck, up
    "heatnet-r50": (64, (3, 4, 6, 3), 1024, (256, 64, 64)),
    "heatnet-small": (16, (1, 1, 2, 2), 128, (64, 32, 32)),
    "heatnet-tiny": (8, (1, 1, 2, 2), 32, (16, 8, 8)),
}


class Bottleneck(nn.Module):
    def __init__(self, cin, planes, stride, dilation):
        super().__init__()
        self.conv1 = nn.Conv2d(cin, planes, 1, bias=False)
        self.bn1 = nn.BatchNorm2d(planes)
        self.conv2 = nn.Conv2d(planes, planes, 3, stride, dilation, dilation, bias=False)
        self.bn2 = nn.BatchNorm2d(planes)
        self.conv3 = nn.Conv2d(planes, planes * 4, 1, bias=False)
        self.bn3 = nn.BatchNorm2d(planes * 4)
        self.down = None
        if stride != 1 or cin != planes * 4:
            self.down = nn.Sequential(nn.Conv2d(cin, planes * 4, 1, stride, bias=False), nn.BatchNorm2d(planes * 4))

    def forward(self, x):
        y = F.relu(self.bn1(self.conv1(x)))
        y = F.relu(self.bn2(self.conv2(y)))
        y = self.bn3(self.conv3(y))
        return F.relu(y + (x if self.down is None else self.down(x)))


def layer(cin, planes, n, stride, dilation):
    # The authors' quirk: block 0 of a dilated layer is not dilated.
    blocks = [Bottleneck(cin, planes, stride, 1)]
    blocks += [Bottleneck(planes * 4, planes, 1, dilation) for _ in range(n - 1)]
    return nn.Sequential(*blocks)


def stem(cin, w):
    return nn.Sequential(nn.Conv2d(cin, w, 7, 2, 3, bias=False), nn.BatchNorm2d(w), nn.ReLU())


class HeatNet(nn.Module):
    def __init__(self, width, blocks, bottleneck, up, classes=13):
        super().__init__()
        w = width
        self.stem, self.stem_t = stem(3, w), stem(1, w)
        self.l1, self.l1_t = layer(w, w, blocks[0], 1, 1), layer(w, w, blocks[0], 1, 1)
        self.l2, self.l2_t = layer(4 * w, 2 * w, blocks[1], 2, 1), layer(4 * w, 2 * w, blocks[1], 2, 1)
        self.l3 = layer(16 * w, 4 * w, blocks[2], 1, 2)
        self.l4 = layer(16 * w, 8 * w, blocks[3], 1, 4)
        c = 32 * w
        self.bins = (1, 2, 3, 6)
        self.stages = nn.ModuleList([nn.Conv2d(c, c, 1, bias=False) for _ in self.bins])
        self.bottleneck = nn.Conv2d(c * 5, bottleneck, 1)
        ups, cin = [], bottleneck
        for cout in up:
            ups.append(nn.Sequential(nn.Conv2d(cin, cout, 3, padding=1), nn.BatchNorm2d(cout), nn.PReLU()))
            cin = cout
        self.ups = nn.ModuleList(ups)
        self.final = nn.Conv2d(cin, classes, 1)

    def forward(self, rgb, th):
        r = self.l2(self.l1(F.max_pool2d(self.stem(rgb), 3, 2, 1)))
        t = self.l2_t(self.l1_t(F.max_pool2d(self.stem_t(th), 3, 2, 1)))
        x = self.l4(self.l3(torch.cat([r, t], 1)))
        h, w = x.shape[2:]
        parts = [F.interpolate(s(F.adaptive_avg_pool2d(x, b)), (h, w), mode="bilinear", align_corners=False)
                 for b, s in zip(self.bins, self.stages)]
        x = F.dropout2d(F.relu(self.bottleneck(torch.cat(parts + [x], 1))), 0.3, self.training)
        for u in self.ups:
            x = F.dropout2d(u(F.interpolate(x, scale_factor=2, mode="bilinear", align_corners=False)), 0.15, self.training)
        return self.final(x)


def time_case(name, batch, h, w, steps):
    net = HeatNet(*PRESETS[name]).train()
    opt = torch.optim.RMSprop(net.parameters(), lr=1e-4)
    rgb, th = torch.randn(batch, 3, h, w), torch.randn(batch, 1, h, w)
    lab = (torch.arange(batch * h * w) // 7 % 13).reshape(batch, h, w)

    def step():
        opt.zero_grad()
        F.cross_entropy(net(rgb, th), lab).backward()
        opt.step()

    step()  # warm-up
    best = float("inf")
    for _ in range(steps):
        t0 = time.perf_counter()
        step()
        best = min(best, time.perf_counter() - t0)
    print(f"{name:14s} batch {batch} {h}x{w}: {best:.3f} s/step (PyTorch CPU, {torch.get_num_threads()} threads)", flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--steps", type=int, default=2)
    ap.add_argument("--batch", type=int, default=8)
    ap.add_argument("--height", type=int, default=320)
    ap.add_argument("--width", type=int, default=640)
    ap.add_argument("--preset", default="heatnet-r50", choices=sorted(PRESETS))
    ap.add_argument("--no-demo", action="store_true")
    a = ap.parse_args()
    torch.set_num_threads(a.threads)
    time_case(a.preset, a.batch, a.height, a.width, a.steps)
    if not a.no_demo:
        time_case("heatnet-tiny", 2, 40, 80, a.steps)


if __name__ == "__main__":
    main()
