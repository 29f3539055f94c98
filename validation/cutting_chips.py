#!/usr/bin/env python3
"""Chip forces of cutting runs: for every chip of at least MIN particles ("major chip"), the peak cutting
force since the previous chip (`peak_cutting_force_before` in summary.json), i.e. the force the tool built up
before that chip split off. The paper compares Evans with "the peak value corresponding to the splitting of
the second chip" (0.8 MN/m at t = 6.5 ms), so these are the figures to set beside it.

    python3 validation/cutting_chips.py [--min 50] RUN_DIR...
"""
import argparse, json, statistics

ap = argparse.ArgumentParser()
ap.add_argument("--min", type=int, default=50, help="particles in a major chip (default 50)")
ap.add_argument("runs", nargs="+")
a = ap.parse_args()
print(f"| run | major chips (>= {a.min} particles): time [ms], particles, peak force before [MN/m] | second major chip [MN/m] |")
print("|---|---|---|")
allf, second = [], []
for d in a.runs:
    r = json.load(open(d + "/summary.json"))["results"]
    major = [c for c in r["chips"] if c["particles"] >= a.min]
    f = [c["peak_cutting_force_before"] / 1e6 for c in major]
    allf += f
    if len(f) >= 2:
        second.append(f[1])
    cells = "; ".join(f"{c['time']*1e3:.1f}, {c['particles']}, {c['peak_cutting_force_before']/1e6:.2f}" for c in major)
    print(f"| {d} | {cells or 'none'} | {f'{f[1]:.2f}' if len(f) >= 2 else '-'} |")
if allf:
    print(f"\nmajor chips: {len(allf)}, peak force before each: mean {statistics.mean(allf):.2f} MN/m, median "
          f"{statistics.median(allf):.2f}, range {min(allf):.2f}-{max(allf):.2f}"
          + (f", standard deviation {statistics.stdev(allf):.2f}" if len(allf) > 1 else ""))
if second:
    print(f"second major chip: {len(second)} runs, mean {statistics.mean(second):.2f} MN/m, range {min(second):.2f}-{max(second):.2f}")
