#!/usr/bin/env python3
"""Growth table of swarm_bench_core results (docs/benchmarks.md, "Scaling to 100 000 robots").

Reads Google Benchmark JSON (run with --benchmark_repetitions=R --benchmark_out=FILE
--benchmark_out_format=json) and prints a Markdown table: one row per N, one column per
benchmark (median wall time, CPU time in brackets), then the exponent b of a least-squares fit
t = a N^b over the sizes in [--fit-from, --fit-to], per column.

  python3 bench/growth_table.py results.json BM_TermsDense BM_TermsSparse --fit-from 1024
"""

import argparse
import json
import math
import sys
from collections import defaultdict


def medians(path):
    """{(benchmark, N): (wall_s, cpu_s)} from the medians (or the single runs) of the file."""
    with open(path) as f:
        data = json.load(f)
    runs = defaultdict(list)
    for b in data["benchmarks"]:
        if b.get("error_occurred"):
            continue
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        name, _, arg = b["run_name"].partition("/N:")
        scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
        runs[(name, int(arg))].append(
            (b["run_type"] == "aggregate", b["real_time"] * scale, b["cpu_time"] * scale))
    out = {}
    for key, values in runs.items():
        aggregates = [v for v in values if v[0]]
        chosen = aggregates[0] if aggregates else values[0]
        out[key] = chosen[1:]
    return out


def fmt(seconds):
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("µs", 1e-6), ("ns", 1e-9)):
        if seconds >= scale:
            value = seconds / scale
            return f"{value:.3g} {unit}"
    return f"{seconds * 1e9:.3g} ns"


def exponent(points):
    if len(points) < 2:
        return None
    xs = [math.log(n) for n, _ in points]
    ys = [math.log(t) for _, t in points]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("json")
    p.add_argument("benchmarks", nargs="+")
    p.add_argument("--fit-from", type=int, default=1024)
    p.add_argument("--fit-to", type=int, default=10**9)
    p.add_argument("--fit-on", choices=("real", "cpu"), default="real",
                   help="time the exponent is fitted to: wall (real) or CPU; on a loaded,\n"
                        "shared machine the CPU time is the cost, the wall time adds the wait")
    args = p.parse_args()
    table = medians(args.json)
    sizes = sorted({n for (name, n) in table if name in args.benchmarks})
    print("| N | " + " | ".join(f"`{b}`" for b in args.benchmarks) + " |")
    print("|---" * (len(args.benchmarks) + 1) + "|")
    for n in sizes:
        cells = []
        for b in args.benchmarks:
            t = table.get((b, n))
            cells.append(f"{fmt(t[0])} ({fmt(t[1])})" if t else "—")
        print(f"| {n} | " + " | ".join(cells) + " |")
    fits = []
    for b in args.benchmarks:
        column = 0 if args.fit_on == "real" else 1
        pts = [(n, table[(b, n)][column]) for n in sizes
               if (b, n) in table and args.fit_from <= n <= args.fit_to]
        e = exponent(pts)
        fits.append(f"**{e:.2f}**" if e is not None else "—")
    print(f"| exponent of the {'wall' if args.fit_on == 'real' else 'CPU'} time (N = {args.fit_from}…) | " + " | ".join(fits) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
