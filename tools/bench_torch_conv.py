#!/usr/bin/python3
"""PyTorch CPU timings of the convolution shapes `heatnet bench` measures, for a ratio.

    MALLOC_TRIM_THRESHOLD_=4294967296 MALLOC_TOP_PAD_=268435456 MALLOC_MMAP_THRESHOLD_=33554432 \
        tools/bench_torch_conv.py [--threads 2] [--batch 4 1] [--json FILE]

Uses Debian's python3-torch. For a fair figure use OpenBLAS (libopenblas0 as the libblas.so.3
alternative), two threads (torch defaults to one here), and the malloc settings above
(glibc's defaults cause page-fault storms in some convolutions). Prints GFLOP/s of forward,
grad-input and grad-weight per shape (2 * multiply-adds / time, best of the repeats).
With --heatnet FILE (the JSON of `heatnet bench conv --json` or `heatnet bench kernels --json`)
it also prints heatnet's GFLOP/s beside PyTorch's and their ratio per shape and pass.
"""
import argparse
import json
import os
import time

import torch
import torch.nn.functional as F

# (name, C, K, kernel, stride, padding, dilation, H, W, grad-input needed)
SHAPES = [
    ("3x3 64->64 @64x64", 64, 64, 3, 1, 1, 1, 64, 64, True),
    ("3x3 128->128 @32x32", 128, 128, 3, 1, 1, 1, 32, 32, True),
    ("3x3 256->256 d2 @16x16", 256, 256, 3, 1, 2, 2, 16, 16, True),
    ("7x7/2 3->64 @128x128", 3, 64, 7, 2, 3, 1, 128, 128, False),
    ("1x1 512->128 @32x32", 512, 128, 1, 1, 0, 1, 32, 32, True),
    ("1x1 2048->2048 @8x8", 2048, 2048, 1, 1, 0, 1, 8, 8, True),
]


def best(fn, repeats):
    fn()  # warm-up
    t = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        t = min(t, time.perf_counter() - t0)
    return t


def compare(path, rows):
    """heatnet / PyTorch GFLOP/s per shape and pass (heatnet names its shapes 'conv <name> b<batch>')."""
    with open(path) as f:
        hn = json.load(f)
    ours = {}
    for r in hn["results"]:
        if r.get("kernel", "conv2d") == "conv2d" and r.get("path", "cpu-device") != "reference":
            ours[(r["shape"], r["pass"])] = r["gflops"]
    print(f"\nheatnet ({hn.get('device', '?')}, FMA peak {hn.get('fma_peak_gflops', 0):.1f} GFLOP/s) vs PyTorch, GFLOP/s")
    for row in rows:
        name = f"conv {row['shape']} b{row['batch']}"
        cells = []
        for pas, key in (("forward", "fwd_gflops"), ("grad-input", "dgrad_gflops"), ("grad-weight", "wgrad_gflops")):
            t, h = row[key], ours.get((name, pas))
            cells.append(f"{pas} {h:6.1f}/{t:6.1f} = {h / t:5.2f}" if t and h else f"{pas}      -")
        print(f"{name:34s} " + "   ".join(cells))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--batch", type=int, nargs="+", default=[4, 1])
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--json", default=None)
    p.add_argument("--heatnet", default=None, help="heatnet bench JSON to compare with")
    a = p.parse_args()
    torch.set_num_threads(a.threads)
    rows = []
    torch.ones(4, 4) @ torch.ones(4, 4)  # loads the BLAS
    with open("/proc/self/maps") as f:
        blas = sorted({l.split()[-1] for l in f if "blas" in l.lower()}) or ["none loaded"]
    print(f"torch {torch.__version__}, {torch.get_num_threads()} threads, BLAS: {', '.join(blas)}")
    for n in a.batch:
        for name, c, k, r, s, pad, d, h, w, need_dx in SHAPES:
            x = torch.randn(n, c, h, w)
            wt = torch.randn(k, c, r, r)
            y = F.conv2d(x, wt, stride=s, padding=pad, dilation=d)
            gy = torch.randn_like(y)
            flops = 2.0 * y.numel() * c * r * r
            fwd = best(lambda: F.conv2d(x, wt, stride=s, padding=pad, dilation=d), a.repeats)
            dgrad = best(lambda: torch.nn.grad.conv2d_input(x.shape, wt, gy, stride=s, padding=pad, dilation=d), a.repeats) if need_dx else None
            wgrad = best(lambda: torch.nn.grad.conv2d_weight(x, wt.shape, gy, stride=s, padding=pad, dilation=d), a.repeats)
            row = {"batch": n, "shape": name, "fwd_gflops": flops / fwd / 1e9,
                   "dgrad_gflops": flops / dgrad / 1e9 if dgrad else None, "wgrad_gflops": flops / wgrad / 1e9}
            rows.append(row)
            dg = f"{row['dgrad_gflops']:7.1f}" if dgrad else "      -"
            print(f"batch {n}  {name:26s} fwd {row['fwd_gflops']:7.1f}  dgrad {dg}  wgrad {row['wgrad_gflops']:7.1f} GFLOP/s")
    if a.heatnet:
        compare(a.heatnet, rows)
    if a.json:
        tmp = f"{a.json}.tmp-{os.getpid()}"
        with open(tmp, "w") as f:
            json.dump({"torch": torch.__version__, "threads": a.threads, "rows": rows}, f, indent=2)
        os.replace(tmp, a.json)


if __name__ == "__main__":
    main()
