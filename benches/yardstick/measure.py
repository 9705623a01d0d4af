#!/usr/bin/env python3
"""The yardstick's two jobs for run.sh: the differential check of a map, and timing whole processes.

    measure.py check-map PROGRAM_MAP.json C_MAP.csv
        Every cell of the C's `map --precise` CSV against the program's `map --out FILE.json`: both land or
        neither, the same first contact, and the largest difference of range. Exit 1 past 1 mm.

    measure.py time RUNS NAME -- CMD... [--- NAME -- CMD...]...
        Runs each command RUNS times, the commands taking turns (so that a change in the machine's load
        falls on all of them alike), stdout and stderr to /dev/null; an environment assignment VAR=VALUE
        before a command is set for it. Prints, after `results:`, one line a command: `NAME median_s best_s
        cpu_median_s`, the median and best wall times and the median CPU time (user + system, all threads),
        which run.sh reads. On a loaded machine the wall time measures the load too; the CPU time of a
        one-thread run much less so.
"""

import csv
import json
import os
import resource
import statistics
import subprocess
import sys
import time


def check_map(json_path, csv_path):
    with open(json_path) as f:
        program = json.load(f)
    with open(csv_path) as f:
        rows = list(csv.reader(f))[1:]
    ranges = [v for row in program["range_m"] for v in row]
    contacts = [v for row in program["first_contact"] for v in row]
    if len(ranges) != len(rows):
        print(f"error: {csv_path}: {len(rows)} cells, the program's map has {len(ranges)}", file=sys.stderr)
        return 1
    worst, where, disagree = 0.0, None, []
    for k, row in enumerate(rows):
        a, b = ranges[k], (float(row[2]) if row[2] else None)
        if (a is None) != (b is None) or (a is not None and contacts[k] != row[3]):
            disagree.append(row)
            continue
        if a is not None and abs(a - b) > worst:
            worst, where = abs(a - b), row[:2]
    print(f"  {len(rows)} cells: the largest difference of range {worst:.1e} m (at {where}), "
          f"{len(disagree)} cells where the landing differs")
    for row in disagree[:5]:
        print(f"  differs: {row}")
    return 0 if worst <= 1e-3 and not disagree else 1


def split_commands(args):
    """NAME -- CMD... groups separated by ---."""
    groups, cur = [], []
    for a in args + ["---"]:
        if a == "---":
            if cur:
                if len(cur) < 3 or cur[1] != "--":
                    raise SystemExit(f"error: expected NAME -- CMD..., found {cur}")
                groups.append((cur[0], cur[2:]))
            cur = []
        else:
            cur.append(a)
    return groups


def run_once(cmd):
    env = dict(os.environ)
    while cmd and "=" in cmd[0] and not cmd[0].startswith("/"):
        k, v = cmd[0].split("=", 1)
        env[k], cmd = v, cmd[1:]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    took = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        raise SystemExit(f"error: {' '.join(cmd)} failed with status {done.returncode}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return took, cpu


def time_commands(runs, groups):
    times = {name: [] for name, _ in groups}
    for _ in range(runs):
        for name, cmd in groups:
            times[name].append(run_once(list(cmd)))
    print("results:")
    for name, _ in groups:
        wall = [t[0] for t in times[name]]
        cpu = [t[1] for t in times[name]]
        print(f"{name} {statistics.median(wall):.4f} {min(wall):.4f} {statistics.median(cpu):.4f}")
    return 0


def main(argv):
    if len(argv) == 4 and argv[1] == "check-map":
        return check_map(argv[2], argv[3])
    if len(argv) > 3 and argv[1] == "time" and argv[2].isdigit() and int(argv[2]) > 0:
        return time_commands(int(argv[2]), split_commands(argv[3:]))
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
