#!/usr/bin/env python3
"""HeatNet's networks in PyTorch, written from REFERENCE.md ("Networks as coded by the
authors") with the authors' module names, so that a state dict of these modules is a state
dict of theirs: ResNet (torchvision names, output stride 8 by dilation, the authors' or the
usual dilation convention), the late-fusion RGB-T encoder (conv1_2, bn1_2, layer1_2,
layer2_2), the authors' PSP head (psp, up_1..3, final), the paper's PSP head (Zhao et al.)
and AdaptSegNet's FCDiscriminator. The presets mirror include/heatnet/nn/presets.hpp.

Also the deterministic weight pattern shared with the C++ tests (tests/nn/pattern_weights.hpp):
every tensor of a state dict is a function of its name and element index, so heatnet-r50's
217 MB of weights need not be committed. Used by tools/make_golden.py and the interop tests.
Only Debian's python3-torch and numpy are needed.
"""
import math

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

# --------------------------------------------------------------------------------------------
# Configurations (mirror presets.cpp)


def resnet_config(depth):
    table = {18: ("basic", [2, 2, 2, 2]), 34: ("basic", [3, 4, 6, 3]),
             50: ("bottleneck", [3, 4, 6, 3]), 101: ("bottleneck", [3, 4, 23, 3])}
    block, blocks = table[depth]
    return {"block": block, "blocks": blocks, "width": 64, "output_stride": 8, "convention": "authors"}


def preset(name, single="rgb", classes=13):
    """The segmentation config of a named preset, as segmentation_preset() in C++."""
    cfg = {"backbone": resnet_config(50), "modality": "rgbt-late", "classes": classes,
           "head": {"kind": "authors", "bins": [1, 2, 3, 6], "bottleneck": 1024, "up": [256, 64, 64],
                    "dropout_bottleneck": 0.3, "dropout_up": 0.15}}
    zhao = name.startswith("pspnet-zhao-")
    if zhao:
        family, size = "pspnet", name[len("pspnet-zhao-"):]
    elif name.startswith("pspnet-"):
        family, size = "pspnet", name[len("pspnet-"):]
    elif name.startswith("heatnet-early-"):
        family, size = "heatnet-early", name[len("heatnet-early-"):]
    elif name.startswith("heatnet-"):
        family, size = "heatnet", name[len("heatnet-"):]
    else:
        raise ValueError(f"unknown preset {name}")
    if size in ("tiny", "small"):
        width, bottleneck, up = (8, 32, [16, 8, 8]) if size == "tiny" else (16, 128, [64, 32, 32])
        cfg["backbone"]["width"] = width
        cfg["backbone"]["blocks"] = [1, 1, 2, 2]
        cfg["head"]["bottleneck"] = bottleneck
        cfg["head"]["up"] = up
    else:
        cfg["backbone"] = resnet_config(int(size[1:]))
    cfg["modality"] = {"pspnet": single, "heatnet": "rgbt-late", "heatnet-early": "rgbt-early"}[family]
    if zhao:
        cfg["backbone"]["convention"] = "all"
        cfg["head"] = zhao_head(cfg["backbone"])
    return cfg


def zhao_head(backbone):
    """The paper's PSPNet head scaled to the backbone: reduction = features / bins, classifier
    width features / 4 (512 for ResNet-50), auxiliary head on layer3 with features / 8 (256)."""
    feats = out_channels(backbone, 3)
    return {"kind": "zhao", "bins": [1, 2, 3, 6], "reduction": feats // 4, "classifier": feats // 4,
            "aux": out_channels(backbone, 2) // 4, "dropout": 0.1, "aux_weight": 0.4}


def expansion(bb):
    return 4 if bb["block"] == "bottleneck" else 1


def planes(bb, layer):
    return bb["width"] << layer


def out_channels(bb, layer):
    return planes(bb, layer) * expansion(bb)


def layer_stride(bb, layer):
    os_ = bb["output_stride"]
    if layer == 0:
        return 1
    if layer == 3 and os_ <= 16:
        return 1
    if layer == 2 and os_ <= 8:
        return 1
    return 2


def layer_dilation(bb, layer, block):
    os_ = bb["output_stride"]
    d = 1
    if layer == 2 and os_ == 8:
        d = 2
    if layer == 3:
        d = 4 if os_ == 8 else 2 if os_ == 16 else 1
    if d > 1 and block == 0 and bb["convention"] == "authors":
        return 1
    return d


# --------------------------------------------------------------------------------------------
# Backbone


class Bottleneck(nn.Module):
    def __init__(self, inplanes, p, stride, dilation):
        super().__init__()
        self.conv1 = nn.Conv2d(inplanes, p, 1, bias=False)
        self.bn1 = nn.BatchNorm2d(p)
        self.conv2 = nn.Conv2d(p, p, 3, stride=stride, padding=dilation, dilation=dilation, bias=False)
        self.bn2 = nn.BatchNorm2d(p)
        self.conv3 = nn.Conv2d(p, p * 4, 1, bias=False)
        self.bn3 = nn.BatchNorm2d(p * 4)
        self.relu = nn.ReLU(inplace=False)
        self.downsample = None
        if stride != 1 or inplanes != p * 4:
            self.downsample = nn.Sequential(nn.Conv2d(inplanes, p * 4, 1, stride=stride, bias=False),
                                            nn.BatchNorm2d(p * 4))

    def forward(self, x):
        y = self.relu(self.bn1(self.conv1(x)))
        y = self.relu(self.bn2(self.conv2(y)))
        y = self.bn3(self.conv3(y))
        s = x if self.downsample is None else self.downsample(x)
        return self.relu(y + s)


class BasicBlock(nn.Module):
    def __init__(self, inplanes, p, stride, dilation):
        super().__init__()
        self.conv1 = nn.Conv2d(inplanes, p, 3, stride=stride, padding=dilation, dilation=dilation, bias=False)
        self.bn1 = nn.BatchNorm2d(p)
        self.conv2 = nn.Conv2d(p, p, 3, padding=dilation, dilation=dilation, bias=False)
        self.bn2 = nn.BatchNorm2d(p)
        self.relu = nn.ReLU(inplace=False)
        self.downsample = None
        if stride != 1 or inplanes != p:
            self.downsample = nn.Sequential(nn.Conv2d(inplanes, p, 1, stride=stride, bias=False), nn.BatchNorm2d(p))

    def forward(self, x):
        y = self.relu(self.bn1(self.conv1(x)))
        y = self.bn2(self.conv2(y))
        s = x if self.downsample is None else self.downsample(x)
        return self.relu(y + s)


def make_layer(bb, layer, inplanes):
    block = Bottleneck if bb["block"] == "bottleneck" else BasicBlock
    mods = []
    for b in range(bb["blocks"][layer]):
        mods.append(block(inplanes if b == 0 else out_channels(bb, layer), planes(bb, layer),
                          layer_stride(bb, layer) if b == 0 else 1, layer_dilation(bb, layer, b)))
    return nn.Sequential(*mods)


def stem(x, conv, bn):
    return F.max_pool2d(F.relu(bn(conv(x))), 3, 2, 1)


class ResNet(nn.Module):
    """torchvision's ResNet without fc."""

    def __init__(self, bb, in_channels):
        super().__init__()
        self.conv1 = nn.Conv2d(in_channels, bb["width"], 7, stride=2, padding=3, bias=False)
        self.bn1 = nn.BatchNorm2d(bb["width"])
        inp = bb["width"]
        for layer in range(4):
            setattr(self, f"layer{layer + 1}", make_layer(bb, layer, inp))
            inp = out_channels(bb, layer)

    def forward(self, x, with_layer3=False):
        y = self.layer2(self.layer1(stem(x, self.conv1, self.bn1)))
        l3 = self.layer3(y)
        y = self.layer4(l3)
        return (y, l3) if with_layer3 else y


class LateFusionEncoder(nn.Module):
    def __init__(self, bb):
        super().__init__()
        w = bb["width"]
        self.conv1 = nn.Conv2d(3, w, 7, stride=2, padding=3, bias=False)
        self.bn1 = nn.BatchNorm2d(w)
        self.conv1_2 = nn.Conv2d(1, w, 7, stride=2, padding=3, bias=False)
        self.bn1_2 = nn.BatchNorm2d(w)
        self.layer1 = make_layer(bb, 0, w)
        self.layer1_2 = make_layer(bb, 0, w)
        self.layer2 = make_layer(bb, 1, out_channels(bb, 0))
        self.layer2_2 = make_layer(bb, 1, out_channels(bb, 0))
        self.layer3 = make_layer(bb, 2, 2 * out_channels(bb, 1))
        self.layer4 = make_layer(bb, 3, out_channels(bb, 2))

    def forward(self, rgb, thermal, with_layer3=False):
        a = self.layer2(self.layer1(stem(rgb, self.conv1, self.bn1)))
        b = self.layer2_2(self.layer1_2(stem(thermal, self.conv1_2, self.bn1_2)))
        l3 = self.layer3(torch.cat([a, b], 1))
        y = self.layer4(l3)
        return (y, l3) if with_layer3 else y


# --------------------------------------------------------------------------------------------
# Heads


class PSPModule(nn.Module):
    """The authors' (Lextal) pyramid pooling: pool -> 1x1 conv C->C, no BN; concat; 1x1 + ReLU."""

    def __init__(self, features, bins, out):
        super().__init__()
        self.stages = nn.ModuleList([nn.Sequential(nn.AdaptiveAvgPool2d((b, b)), nn.Conv2d(features, features, 1, bias=False))
                                     for b in bins])
        self.bottleneck = nn.Conv2d(features * (len(bins) + 1), out, 1)

    def forward(self, x):
        h, w = x.shape[2], x.shape[3]
        priors = [F.interpolate(s(x), size=(h, w), mode="bilinear", align_corners=False) for s in self.stages] + [x]
        return F.relu(self.bottleneck(torch.cat(priors, 1)))


class PSPUpsample(nn.Module):
    def __init__(self, cin, cout):
        super().__init__()
        self.conv = nn.Sequential(nn.Conv2d(cin, cout, 3, padding=1), nn.BatchNorm2d(cout), nn.PReLU())

    def forward(self, x):
        return self.conv(F.interpolate(x, size=(2 * x.shape[2], 2 * x.shape[3]), mode="bilinear", align_corners=False))


class ZhaoPPM(nn.Module):
    """hszhao/semseg's PPM: features.i = pool -> 1x1 conv (no bias) -> BN -> ReLU."""

    def __init__(self, features, reduction, bins):
        super().__init__()
        self.features = nn.ModuleList([nn.Sequential(nn.AdaptiveAvgPool2d(b), nn.Conv2d(features, reduction, 1, bias=False),
                                                     nn.BatchNorm2d(reduction), nn.ReLU(inplace=False)) for b in bins])

    def forward(self, x):
        h, w = x.shape[2], x.shape[3]
        return torch.cat([x] + [F.interpolate(f(x), (h, w), mode="bilinear", align_corners=True) for f in self.features], 1)


def zhao_classifier(cin, mid, classes, p):
    return nn.Sequential(nn.Conv2d(cin, mid, 3, padding=1, bias=False), nn.BatchNorm2d(mid), nn.ReLU(inplace=False),
                         nn.Dropout2d(p), nn.Conv2d(mid, classes, 1))


class SegNet(nn.Module):
    """The segmentation network: feats, then the authors' head (psp, up_1..3, final) or the
    paper's (ppm, cls, aux). Logits at the input's resolution."""

    def __init__(self, cfg):
        super().__init__()
        bb, head, classes = cfg["backbone"], cfg["head"], cfg["classes"]
        self.modality = cfg["modality"]
        self.kind = head["kind"]
        if self.modality == "rgbt-late":
            self.feats = LateFusionEncoder(bb)
        else:
            self.feats = ResNet(bb, {"rgb": 3, "thermal": 1, "rgbt-early": 4}[self.modality])
        feats = out_channels(bb, 3)
        if self.kind == "authors":
            self.psp = PSPModule(feats, head["bins"], head["bottleneck"])
            self.drop_1 = nn.Dropout2d(head["dropout_bottleneck"])
            cin = head["bottleneck"]
            for i, c in enumerate(head["up"]):
                setattr(self, f"up_{i + 1}", PSPUpsample(cin, c))
                cin = c
            self.drop_2 = nn.Dropout2d(head["dropout_up"])
            self.final = nn.Sequential(nn.Conv2d(cin, classes, 1))
        else:
            self.ppm = ZhaoPPM(feats, head["reduction"], head["bins"])
            self.cls = zhao_classifier(feats + head["reduction"] * len(head["bins"]), head["classifier"], classes,
                                       head["dropout"])
            self.aux = zhao_classifier(out_channels(bb, 2), head["aux"], classes, head["dropout"])

    def encode(self, image, thermal, with_layer3):
        if self.modality == "rgbt-late":
            return self.feats(image, thermal, with_layer3)
        if self.modality == "rgbt-early":
            image = torch.cat([image, thermal], 1)
        return self.feats(image, with_layer3)

    def forward(self, image, thermal=None, with_aux=False):
        h, w = image.shape[2], image.shape[3]
        if self.kind == "authors":
            p = self.drop_1(self.psp(self.encode(image, thermal, False)))
            p = self.drop_2(self.up_1(p))
            p = self.drop_2(self.up_2(p))
            p = self.drop_2(self.up_3(p))
            return self.final(p)
        f, l3 = self.encode(image, thermal, True)
        # semseg resizes with align_corners=True (the authors' head uses False)
        up = lambda t: F.interpolate(t, (h, w), mode="bilinear", align_corners=True)  # noqa: E731
        out = up(self.cls(self.ppm(f)))
        return (out, up(self.aux(l3))) if with_aux else out


class FCDiscriminator(nn.Module):
    def __init__(self, classes, ndf=64):
        super().__init__()
        self.conv1 = nn.Conv2d(classes, ndf, 4, 2, 1)
        self.conv2 = nn.Conv2d(ndf, ndf * 2, 4, 2, 1)
        self.conv3 = nn.Conv2d(ndf * 2, ndf * 4, 4, 2, 1)
        self.conv4 = nn.Conv2d(ndf * 4, ndf * 8, 4, 2, 1)
        self.classifier = nn.Conv2d(ndf * 8, 1, 4, 2, 1)

    def forward(self, x, upsample_to_input=False):
        y = x
        for c in (self.conv1, self.conv2, self.conv3, self.conv4):
            y = F.leaky_relu(c(y), 0.2)
        y = self.classifier(y)
        if upsample_to_input:
            y = F.interpolate(y, size=x.shape[2:], mode="bilinear", align_corners=False)
        return y


class AuthorsModel(nn.Module):
    """The container the authors' train.py saves: trgb_segnet + critics (a ModuleList)."""

    def __init__(self, cfg, ndf=64):
        super().__init__()
        self.trgb_segnet = SegNet(cfg)
        self.critics = nn.ModuleList([FCDiscriminator(cfg["classes"], ndf)])


def set_dropout(model, p):
    for m in model.modules():
        if isinstance(m, nn.Dropout2d):
            m.p = p


# --------------------------------------------------------------------------------------------
# The deterministic weight pattern (same definition in tests/nn/pattern_weights.hpp)

_M64 = (1 << 64) - 1


def _fnv1a64(name):
    h = 0xCBF29CE484222325
    for b in name.encode():
        h = ((h ^ b) * 0x100000001B3) & _M64
    return h


def pattern_uniform(name, n):
    """n float32 values in [-1, 1), exact multiples of 2^-23: splitmix64 of
    fnv1a64(name) ^ (index * golden), top 24 bits."""
    with np.errstate(over="ignore"):
        i = np.arange(n, dtype=np.uint64)
        x = np.uint64(_fnv1a64(name)) ^ (i * np.uint64(0x9E3779B97F4A7C15))
        x = x + np.uint64(0x9E3779B97F4A7C15)
        x = (x ^ (x >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        x = (x ^ (x >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
        x = x ^ (x >> np.uint64(31))
    return (x >> np.uint64(40)).astype(np.float32) / np.float32(1 << 23) - np.float32(1)


def pattern_tensor(name, shape, names):
    """The value of state-dict entry `name` (shape `shape`) given every name in the dict. Each
    value is one float32 rounding (or exact), so NumPy and C++ agree bit for bit."""
    n = int(np.prod(shape)) if len(shape) else 1
    base = name.rsplit(".", 1)[0] if "." in name else ""
    leaf = name.rsplit(".", 1)[-1]
    is_bn = (base + ".running_mean") in names if base else "running_mean" in names
    if leaf == "num_batches_tracked":
        return np.zeros(shape, dtype=np.int64)
    u = pattern_uniform(name, n)
    if len(shape) == 4:  # conv weight: uniform with variance 2 / fan_in (He)
        fan_in = shape[1] * shape[2] * shape[3]
        v = u * np.float32(math.sqrt(6.0 / fan_in))
    elif is_bn and leaf == "weight":
        v = np.float32(1) + np.float32(0.25) * u
    elif is_bn and leaf == "running_var":
        v = np.float32(1) + np.float32(0.25) * u
    elif is_bn and leaf in ("bias", "running_mean"):
        v = np.float32(0.1) * u
    elif leaf == "weight":  # PReLU
        v = np.float32(0.25) + np.float32(0.0625) * u
    else:  # conv bias
        v = np.float32(0.1) * u
    return v.astype(np.float32).reshape(shape)


def fill_with_pattern(module):
    sd = module.state_dict()
    names = set(sd)
    with torch.no_grad():
        for name, t in sd.items():
            t.copy_(torch.from_numpy(pattern_tensor(name, tuple(t.shape), names)))


# --------------------------------------------------------------------------------------------
# safetensors without the safetensors package (the format: 8-byte little-endian header length,
# JSON header, raw little-endian C-order bytes)

_ST = {torch.float32: "F32", torch.float16: "F16", torch.bfloat16: "BF16", torch.int64: "I64", torch.int32: "I32",
       torch.uint8: "U8"}
_ST_BACK = {v: k for k, v in _ST.items()}


def write_safetensors(tensors, path):
    import json
    import os
    import struct
    header, blobs, offset = {"__metadata__": {"format": "pt"}}, [], 0
    for name in sorted(tensors):
        t = tensors[name].detach().contiguous().cpu()
        raw = t.reshape(-1).view(torch.uint8).numpy().tobytes() if t.numel() else b""
        header[name] = {"dtype": _ST[t.dtype], "shape": list(t.shape), "data_offsets": [offset, offset + len(raw)]}
        blobs.append(raw)
        offset += len(raw)
    text = json.dumps(header, separators=(",", ":")).encode()
    text += b" " * ((8 - len(text) % 8) % 8)
    tmp = f"{path}.tmp-{os.getpid()}"
    with open(tmp, "wb") as f:
        f.write(struct.pack("<Q", len(text)) + text + b"".join(blobs))
    os.replace(tmp, path)


def read_safetensors(path):
    import json
    import struct
    with open(path, "rb") as f:
        data = f.read()
    (n,) = struct.unpack("<Q", data[:8])
    header = json.loads(data[8:8 + n])
    out = {}
    for name, info in header.items():
        if name == "__metadata__":
            continue
        b, e = info["data_offsets"]
        raw = bytearray(data[8 + n + b:8 + n + e])
        t = torch.frombuffer(raw, dtype=torch.uint8) if raw else torch.empty(0, dtype=torch.uint8)
        out[name] = t.view(_ST_BACK[info["dtype"]]).reshape(info["shape"]).clone()
    return out
