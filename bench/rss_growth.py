#!/usr/bin/env python3
"""Growth of every process's RSS in a soak's rss.csv (bench/soak.sh; docs/benchmarks.md).

  python3 bench/rss_growth.py RSS_CSV WARMUP_MIN THRESHOLD_KB_MIN

Per process, over the samples after WARMUP_MIN minutes, in kB/min: growth = (peak of the
second half - peak of the first half) / half the time, which a leak shows and a bounded sawtooth
(Cyclone's receive rings, bench/soak.sh) does not; and the least-squares slope for reference.
Exit 1 when a growth exceeds THRESHOLD_KB_MIN (or a process has fewer than 6 samples after the
warm-up).
"""
import csv, sys
path, warmup_min, threshold = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
series = {}
with open(path) as f:
    for row in csv.DictReader(f):
        series.setdefault(row["process"], []).append((float(row["t_s"]) / 60, int(row["rss_kb"])))
worst = 0.0
print(f"{'process':<16}{'samples':>8}{'first kB':>10}{'last kB':>10}{'peak kB':>10}"
      f"{'growth':>10}{'slope':>10}   (kB/min after the warm-up)")
for name in sorted(series):
    pts = [(t, r) for t, r in series[name] if t >= warmup_min]
    if len(pts) < 6:
        print(f"{name:<16} too few samples after the warm-up ({len(pts)})")
        worst = float("inf")
        continue
    n = len(pts)
    half = (pts[-1][0] - pts[0][0]) / 2
    mid = pts[0][0] + half
    growth = (max(r for t, r in pts if t >= mid) - max(r for t, r in pts if t < mid)) / half
    mt = sum(t for t, _ in pts) / n
    mr = sum(r for _, r in pts) / n
    slope = sum((t - mt) * (r - mr) for t, r in pts) / sum((t - mt) ** 2 for t, _ in pts)
    worst = max(worst, growth)
    peak = max(r for _, r in series[name])
    print(f"{name:<16}{n:>8}{pts[0][1]:>10}{pts[-1][1]:>10}{peak:>10}{growth:>10.2f}{slope:>10.2f}")
ok = worst <= threshold
print(f"soak: largest growth after {warmup_min:g} min: {worst:.2f} kB/min "
      f"({'within' if ok else 'ABOVE'} the threshold {threshold:g} kB/min)")
sys.exit(0 if ok else 1)
