#!/usr/bin/env python3
"""Reads a callgrind profile of a release binary instruction by instruction: how docs/performance-log.md's rounds
counted where the batch's right-hand side spends its instructions. Needs valgrind, binutils (objdump, addr2line)
and Python 3.

    cargo build --release --no-default-features --features bench --example batch_profile
    B=target/release/examples/batch_profile
    ROUNDS=1 valgrind --tool=callgrind --dump-instr=yes --callgrind-out-file=cg.out $B
    python3 benches/profile/callgrind.py calls cg.out          # calls of the right-hand side
    python3 benches/profile/callgrind.py kinds cg.out $B       # instructions a call, by mnemonic
    python3 benches/profile/callgrind.py lines cg.out $B       # instructions a call, by source line

`FUNCTION` (default `Call>::eval::called`, the batch's right-hand side) picks the functions by a part of their
demangled names; `kinds` and `lines` give their instructions over their calls. `lines` names each instruction by the first frame of its
inline chain in the crate's flight code (`rhs`, `trig`, `kernel`, `batch`), or its innermost frame.
"""
import collections
import os
import re
import signal
import subprocess
import sys

FUNCTION = os.environ.get("FUNCTION", "Call>::eval::called")
FRAMES = re.compile(os.environ.get("FRAMES", r"^(rhs|trig|kernel|batch)\.rs"))


def demangle(names):
    out = subprocess.run(["c++filt"], input="\n".join(names), capture_output=True, text=True).stdout
    return dict(zip(names, out.splitlines()))


def read(path):
    """Instruction counts by address, the functions' names by id, and the calls to each function id."""
    cost, names, calls = collections.Counter(), {}, collections.Counter()
    addr, callee, skip = 0, None, False
    for line in open(path):
        m = re.match(r"^(c?fn)=\((\d+)\)(?: (.*))?", line)
        if m:
            if m.group(3):
                names[m.group(2)] = m.group(3).strip()
            if m.group(1) == "cfn":
                callee = m.group(2)
            continue
        if line.startswith("calls="):
            calls[callee] += int(line.split("=")[1].split()[0])
            skip = True  # the next cost line is the call's inclusive cost, not an instruction's own
            continue
        m = re.match(r"^(0x[0-9a-f]+|\+\d+|-\d+|\*)\s+\S+\s+(\d+)", line)
        if m:
            a = m.group(1)
            if a.startswith("0x"):
                addr = int(a, 16)
            elif a[0] in "+-":
                addr += int(a)
            if skip:
                skip = False
            else:
                cost[addr] += int(m.group(2))
    return cost, names, calls


def calls_of(names, calls):
    plain = demangle(list(names.values()))
    return sum(n for i, n in calls.items() if FUNCTION in plain.get(names.get(i, ""), ""))


def disassembly(binary):
    """Each instruction's mnemonic, operands and function, by address."""
    dis, func = {}, None
    out = subprocess.run(["objdump", "-d", "-C", "--no-show-raw-insn", binary], capture_output=True, text=True)
    for line in out.stdout.splitlines():
        m = re.match(r"^([0-9a-f]+) <(.*)>:$", line)
        if m:
            func = m.group(2)
            continue
        m = re.match(r"^\s+([0-9a-f]+):\s+(\S+)\s*(.*)$", line)
        if m:
            dis[int(m.group(1), 16)] = (m.group(2), m.group(3), func)
    return dis


def matching(cost, dis):
    """The executed addresses of every function whose name holds FUNCTION (the batch's right-hand side is built
    twice, for the flights' steps and for the contact searches' trial steps: both are counted, as their calls)."""
    addrs = [a for a in sorted(dis) if FUNCTION in dis[a][2] and cost.get(a, 0) > 0]
    if not addrs:
        sys.exit(f"no function with {FUNCTION!r} in its name has instructions in the profile")
    return addrs


def main():
    signal.signal(signal.SIGPIPE, signal.SIG_DFL)  # a pipe into `head` ends the listing quietly
    if len(sys.argv) < 3 or sys.argv[1] not in ("calls", "kinds", "lines"):
        sys.exit(__doc__)
    cost, names, calls = read(sys.argv[2])
    n = calls_of(names, calls)
    if sys.argv[1] == "calls":
        print(f"{n} calls of {FUNCTION}")
        return
    if len(sys.argv) < 4 or n == 0:
        sys.exit("give the binary too, and a profile in which the function is called")
    dis = disassembly(sys.argv[3])
    addrs = matching(cost, dis)
    total = sum(cost[a] for a in addrs)
    print(f"{n} calls, {total / n:.1f} instructions a call")
    by = collections.Counter()
    if sys.argv[1] == "kinds":
        for a in addrs:
            mnemonic, operands, _ = dis[a]
            memory = "(" in operands
            by[mnemonic + (" store" if memory and operands.rstrip().endswith(")") else " load" if memory else "")] += cost[a]
    else:
        out = subprocess.run(
            ["addr2line", "-e", sys.argv[3], "-i", "-a", "-s", "-p"],
            input="\n".join(hex(a) for a in addrs),
            capture_output=True,
            text=True,
        ).stdout
        for chunk in re.split(r"\n(?=0x)", out.strip()):
            lines = chunk.split("\n")
            a = int(lines[0].split(":")[0], 16)
            frames = [lines[0].split(": ", 1)[1]] + [l.split("(inlined by) ")[1] for l in lines[1:] if "inlined by" in l]
            frames = [re.sub(r" \(discriminator \d+\)", "", f) for f in frames]
            ours = [f for f in frames if FRAMES.match(f)]
            by[ours[0] if ours else frames[0]] += cost[a]
    for key, c in by.most_common(60):
        print(f"{c / n:8.1f}  {key}")


if __name__ == "__main__":
    main()
