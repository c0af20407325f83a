#!/usr/bin/env python3
"""Table of several `heatnet bench kernels --json FILE` launches: for every row, the median and
range over the launches of its share per CPU-second (convolutions of the FMA peak, bar 30%;
memory-bound kernels of the copy bandwidth, compute-bound ones of the FMA peak, bar 50%) and in
how many launches it met its bar.

Why launches: on these shared machines a whole process can run its kernels 10-45% slower than
the next one (ARCHITECTURE.md, ops: conv2d), so one launch's row can read low or high by luck.

usage: bench_kernels_launches.py 'bk_*.json'
   e.g. for i in 1 2 3 4 5; do heatnet bench kernels --json bk_$i.json > /dev/null; done
"""
import glob
import json
import statistics as st
import sys

CONV_BAR, MEMORY_BAR = 0.30, 0.50


def rows(path):
    """(name, share per CPU-second, bar) for every result of one launch."""
    out = []
    for r in json.load(open(path))["results"]:
        if r.get("kernel") == "conv2d":
            out.append((f'{r["shape"]} {r["pass"]}', r["fraction_of_peak_per_cpu_second"], CONV_BAR))
        elif r.get("bound") == "compute":
            out.append((f'{r["kernel"]} (of the FMA peak)', r["fraction_of_peak_per_cpu_second"], MEMORY_BAR))
        else:
            out.append((r["kernel"], r["fraction_of_copy_per_cpu_second"], MEMORY_BAR))
    return out


def main() -> int:
    files = sorted(glob.glob(sys.argv[1])) if len(sys.argv) == 2 else []
    if not files:
        print("usage: bench_kernels_launches.py 'GLOB' (heatnet bench kernels --json files)", file=sys.stderr)
        return 2
    table = {}
    for f in files:
        try:
            for name, share, bar in rows(f):
                table.setdefault(name, (bar, []))[1].append(share)
        except (OSError, ValueError, KeyError) as e:
            print(f"{f}: not a bench kernels result ({e})", file=sys.stderr)
            return 2
    print(f"{len(files)} launches; share per CPU-second: median (min-max), launches at the bar")
    print("| row | median | range | at the bar |")
    print("|---|---|---|---|")
    short = 0
    for name, (bar, shares) in table.items():
        met = sum(s >= bar for s in shares)
        short += st.median(shares) < bar
        print(f"| {name} | {100 * st.median(shares):.1f}% | {100 * min(shares):.1f}-{100 * max(shares):.1f}% "
              f"| {met} of {len(shares)} |")
    print(f"rows whose median is under the bar: {short}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
