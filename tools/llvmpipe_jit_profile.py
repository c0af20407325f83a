#!/usr/bin/env python3
"""Where a running lavapipe process spends its time inside llvmpipe's JIT-compiled shaders.

    tools/llvmpipe_jit_profile.py PID OUT [SECONDS]

Debian's release Mesa ignores GALLIVM_DEBUG=asm, and perf cannot name JIT code, so this samples
the process with `perf record`, dumps its anonymous executable mappings with gdb, disassembles
them with objdump and writes OUT.asm: every instruction with its sample count, plus a summary
of the hottest opcodes on stdout. Run the kernel long enough (e.g. `heatnet bench conv --only
... --repeats 100`) and give the PID of the running process. Needs perf, gdb and objdump.
"""
import collections
import re
import subprocess
import sys


def main():
    if len(sys.argv) < 3:
        sys.exit("usage: llvmpipe_jit_profile.py PID OUT [SECONDS]")
    pid, out = sys.argv[1], sys.argv[2]
    secs = sys.argv[3] if len(sys.argv) > 3 else "1"
    subprocess.run(["perf", "record", "-o", out + ".data", "-p", pid, "--", "sleep", secs], capture_output=True)
    maps = subprocess.run(["gdb", "-p", pid, "-batch", "-ex", "info proc mappings"], capture_output=True, text=True).stdout
    regions = []
    for line in maps.splitlines():
        f = line.split()
        # start, end, size, offset, perms and no file name: an anonymous mapping
        if len(f) == 5 and f[0].startswith("0x") and "x" in f[4]:
            regions.append((int(f[0], 16), int(f[1], 16)))
    cmds = []
    for i, (a, b) in enumerate(regions):
        cmds += ["-ex", "dump binary memory %s.%d.bin 0x%x 0x%x" % (out, i, a, b)]
    subprocess.run(["gdb", "-p", pid, "-batch"] + cmds, capture_output=True)
    ips = subprocess.run(["perf", "script", "-i", out + ".data", "-F", "ip"], capture_output=True, text=True).stdout.split()
    counts = collections.Counter(int(x, 16) for x in ips)
    ops = collections.Counter()
    in_jit = 0
    with open(out + ".asm", "w") as fo:
        for i, (a, b) in enumerate(regions):
            n = sum(v for k, v in counts.items() if a <= k < b)
            if n == 0:
                continue
            in_jit += n
            asm = subprocess.run(["objdump", "-D", "-b", "binary", "-mi386:x86-64", "--adjust-vma=0x%x" % a,
                                  "%s.%d.bin" % (out, i)], capture_output=True, text=True).stdout
            fo.write("== region %x-%x: %d samples\n" % (a, b, n))
            for line in asm.splitlines():
                m = re.match(r"\s*([0-9a-f]+):", line)
                c = counts.get(int(m.group(1), 16), 0) if m else 0
                fo.write("%6s %s\n" % (c or "", line))
                parts = line.split("\t")
                if c and len(parts) >= 3 and parts[2].split():
                    ops[parts[2].split()[0] + (" (mem)" if "(" in parts[2] else "")] += c
    print("samples %d, in JIT code %d; hottest opcodes:" % (len(ips), in_jit))
    for op, c in ops.most_common(25):
        print("  %-24s %6d" % (op, c))


if __name__ == "__main__":
    main()
