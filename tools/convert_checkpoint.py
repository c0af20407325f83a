#!/usr/bin/env python3
"""Convert PyTorch checkpoints to heatnet's safetensors files and back.

    convert_checkpoint.py to-safetensors IN.pth OUT.safetensors [--key KEY] [--strip PREFIX]
    convert_checkpoint.py to-torch IN.safetensors OUT.pth

IN.pth may be a bare state dict or a dict holding one under "state_dict", "model" or KEY (the
authors' train.py and torchvision both work). Names are kept as they are: heatnet itself
accepts the "module.", "trgb_segnet." and "critics.0." prefixes when loading. Only Debian's
python3-torch (and numpy) is needed; the safetensors format is written here directly.
"""
import argparse
import json
import os
import struct
import sys

import torch

DTYPES = {
    torch.float32: "F32", torch.float16: "F16", torch.bfloat16: "BF16",
    torch.int64: "I64", torch.int32: "I32", torch.uint8: "U8",
}
BACK = {v: k for k, v in DTYPES.items()}
SIZES = {"F32": 4, "F16": 2, "BF16": 2, "I64": 8, "I32": 4, "U8": 1}


def fail(msg):
    print(f"convert_checkpoint: error: {msg}", file=sys.stderr)
    sys.exit(2)


def state_dict_of(obj, key):
    if key:
        if not isinstance(obj, dict) or key not in obj:
            fail(f"no entry '{key}' in the checkpoint")
        obj = obj[key]
    elif isinstance(obj, dict):
        for k in ("state_dict", "model"):
            if k in obj and isinstance(obj[k], dict):
                obj = obj[k]
                break
    if hasattr(obj, "state_dict") and not isinstance(obj, dict):
        obj = obj.state_dict()
    tensors = {k: v for k, v in obj.items() if isinstance(v, torch.Tensor)}
    if not tensors:
        fail("the checkpoint holds no tensors")
    return tensors


def write_atomic(path, data):
    tmp = f"{path}.tmp-{os.getpid()}"
    with open(tmp, "wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def to_safetensors(src, dst, key, strip):
    tensors = state_dict_of(torch.load(src, map_location="cpu"), key)
    header, blobs, offset = {"__metadata__": {"format": "pt"}}, [], 0
    for name in sorted(tensors):
        t = tensors[name].detach().contiguous().cpu()
        if t.dtype not in DTYPES:
            fail(f"{src}: tensor '{name}' has dtype {t.dtype}, which safetensors here does not carry")
        if strip and name.startswith(strip):
            name = name[len(strip):]
        # Raw little-endian bytes, whatever the dtype (bfloat16 has no numpy type).
        raw = t.reshape(-1).view(torch.uint8).numpy().tobytes() if t.numel() else b""
        header[name] = {"dtype": DTYPES[t.dtype], "shape": list(t.shape), "data_offsets": [offset, offset + len(raw)]}
        blobs.append(raw)
        offset += len(raw)
    text = json.dumps(header, separators=(",", ":")).encode()
    text += b" " * ((8 - len(text) % 8) % 8)
    write_atomic(dst, struct.pack("<Q", len(text)) + text + b"".join(blobs))
    print(f"{dst}: {len(tensors)} tensors, {offset} bytes")


def to_torch(src, dst):
    with open(src, "rb") as f:
        data = f.read()
    if len(data) < 8:
        fail(f"{src}: not a safetensors file")
    (n,) = struct.unpack("<Q", data[:8])
    if 8 + n > len(data):
        fail(f"{src}: header length {n} runs past the end of the file")
    header = json.loads(data[8:8 + n])
    base = 8 + n
    out = {}
    for name, info in header.items():
        if name == "__metadata__":
            continue
        begin, end = info["data_offsets"]
        dtype = BACK.get(info["dtype"])
        if dtype is None:
            fail(f"{src}: tensor '{name}' has unsupported dtype {info['dtype']}")
        raw = bytearray(data[base + begin:base + end])
        t = torch.frombuffer(raw, dtype=torch.uint8) if raw else torch.empty(0, dtype=torch.uint8)
        out[name] = t.view(dtype).reshape(info["shape"]).clone()
    tmp = f"{dst}.tmp-{os.getpid()}"
    torch.save(out, tmp)
    os.replace(tmp, dst)
    print(f"{dst}: {len(out)} tensors")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    a = sub.add_parser("to-safetensors")
    a.add_argument("src")
    a.add_argument("dst")
    a.add_argument("--key", default=None, help="entry of the checkpoint dict that holds the state dict")
    a.add_argument("--strip", default=None, help="prefix to remove from every name")
    b = sub.add_parser("to-torch")
    b.add_argument("src")
    b.add_argument("dst")
    args = p.parse_args()
    if args.cmd == "to-safetensors":
        to_safetensors(args.src, args.dst, args.key, args.strip)
    else:
        to_torch(args.src, args.dst)


if __name__ == "__main__":
    main()
