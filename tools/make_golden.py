#!/usr/bin/python3
"""Writes the PyTorch golden files under tests/golden/ that tests/nn/torch_parity_test.cpp
compares heatnet against. Rerun with Debian's PyTorch:

    /usr/bin/python3 tools/make_golden.py [--out tests/golden]

Each case is a folder with manifest.json, the inputs (.npy), PyTorch's logits in eval-mode and
train-mode batch norm (dropout p = 0, so train mode is deterministic), labels.npy and in the
manifest the cross-entropy loss of the train-mode logits against them (the paper's
CE + 0.4 CE(aux) for the Zhao head). heatnet-tiny also has its weights (weights.safetensors,
drawn here), every parameter's gradient of that loss (grads.safetensors) and the running
statistics after the train-mode forward. The other cases take their weights from the pattern
in heatnet_torch.py (heatnet-r50's 217 MB are computed on both sides, not committed). PyTorch
runs in float64 on float32 weights and inputs, so the files hold the exact network's outputs
rounded to float32.
"""
import argparse
import json
import os
import sys

import numpy as np
import torch
import torch.nn.functional as F

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import heatnet_torch as ht  # noqa: E402

CASES = [
    # name, preset, single modality, batch, height, width, weights, gradients
    ("heatnet-tiny", "heatnet-tiny", "rgb", 2, 32, 48, "file", True),
    ("heatnet-r50", "heatnet-r50", "rgb", 1, 64, 64, "pattern", False),
    ("heatnet-early-tiny", "heatnet-early-tiny", "rgb", 2, 32, 32, "pattern", False),
    ("pspnet-tiny-thermal", "pspnet-tiny", "thermal", 2, 32, 40, "pattern", False),
    ("pspnet-zhao-tiny", "pspnet-zhao-tiny", "rgb", 2, 32, 32, "pattern", False),
]


def drawn_weights(model, seed):
    """Weights a trained network might have: He-normal convs, BN affine and running
    statistics away from their defaults, so eval mode is not the identity."""
    g = torch.Generator().manual_seed(seed)
    sd = model.state_dict()
    with torch.no_grad():
        for name, t in sd.items():
            leaf = name.rsplit(".", 1)[-1]
            bn = name.rsplit(".", 1)[0] + ".running_mean" in sd
            if leaf == "num_batches_tracked":
                continue
            if t.dim() == 4:
                t.copy_(torch.randn(t.shape, generator=g) * (2.0 / (t.shape[1] * t.shape[2] * t.shape[3])) ** 0.5)
            elif bn and leaf in ("weight",):
                t.copy_(1 + 0.2 * torch.randn(t.shape, generator=g))
            elif bn and leaf == "running_var":
                t.copy_(0.5 + torch.rand(t.shape, generator=g))
            elif leaf == "weight":  # PReLU
                t.copy_(0.25 + 0.05 * torch.randn(t.shape, generator=g))
            else:
                t.copy_(0.1 * torch.randn(t.shape, generator=g))


def save_npy(path, array):
    tmp = path + ".tmp.npy"
    np.save(tmp, array)
    os.replace(tmp, path)


def run_case(out, name, preset, single, n, h, w, weights, grads, seed):
    cfg = ht.preset(preset, single)
    model = ht.SegNet(cfg)
    ht.set_dropout(model, 0.0)
    if weights == "file":
        drawn_weights(model, seed)
    else:
        ht.fill_with_pattern(model)
    d = os.path.join(out, name)
    os.makedirs(d, exist_ok=True)
    if weights == "file":
        ht.write_safetensors(model.state_dict(), os.path.join(d, "weights.safetensors"))
    g = torch.Generator().manual_seed(seed + 1)
    modality = cfg["modality"]
    rgb_c = {"rgb": 3, "thermal": 1}.get(modality, 3)
    image = torch.rand((n, rgb_c, h, w), generator=g) * 2 - 1
    thermal = torch.rand((n, 1, h, w), generator=g) * 2 - 1 if modality.startswith("rgbt") else None
    labels = torch.randint(0, cfg["classes"], (n, h, w), generator=g)
    save_npy(os.path.join(d, "image.npy"), image.numpy().astype(np.float32))
    if thermal is not None:
        save_npy(os.path.join(d, "thermal.npy"), thermal.numpy().astype(np.float32))
    model = model.double()
    x = image.double()
    t = thermal.double() if thermal is not None else None
    zhao = cfg["head"]["kind"] == "zhao"
    manifest = {"preset": preset, "modality": single, "classes": cfg["classes"], "shape": [n, h, w],
                "weights": weights, "thermal": thermal is not None, "gradients": grads, "zhao": zhao}

    model.eval()
    with torch.no_grad():
        out_eval = model(x, t, with_aux=True) if zhao else model(x, t)
    if zhao:
        out_eval, aux_eval = out_eval
        save_npy(os.path.join(d, "aux_eval.npy"), aux_eval.float().numpy())
    save_npy(os.path.join(d, "logits_eval.npy"), out_eval.float().numpy())

    model.train()
    params = {k: p for k, p in model.named_parameters()}
    out_train = model(x, t, with_aux=True) if zhao else model(x, t)
    if zhao:
        out_train, aux_train = out_train
        save_npy(os.path.join(d, "aux_train.npy"), aux_train.detach().float().numpy())
        # The paper's loss: main + 0.4 aux.
        loss = F.cross_entropy(out_train, labels) + cfg["head"]["aux_weight"] * F.cross_entropy(aux_train, labels)
    else:
        loss = F.cross_entropy(out_train, labels)
    save_npy(os.path.join(d, "logits_train.npy"), out_train.detach().float().numpy())
    manifest["loss_train"] = float(loss)
    save_npy(os.path.join(d, "labels.npy"), labels.numpy().astype(np.int64))
    if grads:
        loss.backward()
        ht.write_safetensors({k: p.grad.float() for k, p in params.items()}, os.path.join(d, "grads.safetensors"))
        running = {k: v.float() for k, v in model.state_dict().items() if k.endswith(("running_mean", "running_var"))}
        ht.write_safetensors(running, os.path.join(d, "running_after_train.safetensors"))
    with open(os.path.join(d, "manifest.json"), "w") as f:
        json.dump(manifest, f, indent=1)
    scale = float(out_eval.abs().mean()), float(out_train.abs().mean())
    print(f"{name}: {sum(p.numel() for p in params.values())} parameters, mean |logit| eval {scale[0]:.4g} "
          f"train {scale[1]:.4g}, loss {float(loss):.6g}")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "golden"))
    p.add_argument("--only", default=None, help="one case name")
    args = p.parse_args()
    torch.set_num_threads(max(1, min(2, os.cpu_count() or 1)))
    for i, case in enumerate(CASES):
        if args.only and case[0] != args.only:
            continue
        run_case(args.out, *case, seed=100 + 10 * i)


if __name__ == "__main__":
    main()
