#!/usr/bin/env python3
"""Table of `heatnet bench conv --against SWITCH --json FILE` runs: for each layer and pass, the
medians over the files of the share of the same-run FMA peak per CPU-second before (switch set)
and after, and the median of the per-run speed-ups (before / after CPU seconds).

usage: bench_conv_against_table.py 'r5_*.json'
"""
import glob
import json
import statistics as st
import sys


def main() -> int:
    files = sorted(glob.glob(sys.argv[1])) if len(sys.argv) == 2 else []
    if not files:
        print("usage: bench_conv_against_table.py 'GLOB' (bench conv --against ... --json files)", file=sys.stderr)
        return 2
    runs = []
    for f in files:
        results = json.load(open(f))["results"]
        if not results or "old_cpu_seconds" not in results[0]:
            print(f"{f}: not a bench conv --against result", file=sys.stderr)
            return 2
        runs.append({(r["shape"], r["pass"]): r for r in results})
    print("| layer | pass | batch | before | after | speed-up |")
    print("|---|---|---|---|---|---|")
    for key in runs[0]:
        rs = [r[key] for r in runs if key in r]
        before = st.median(x["old_fraction_of_peak_per_cpu_second"] for x in rs) * 100
        after = st.median(x["fraction_of_peak_per_cpu_second"] for x in rs) * 100
        speedup = st.median(x["old_cpu_seconds"] / x["cpu_seconds"] for x in rs)
        shape, batch = key[0].rsplit(" b", 1)
        print(f"| {shape.replace('conv ', '')} | {key[1]} | {batch} | {before:.0f}% | {after:.0f}% | {speedup:.2f}x |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
