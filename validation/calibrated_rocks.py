#!/usr/bin/env python3
"""The shipped calibrated 2D rocks (examples/materials/calibrated_*_2d.toml) on the built-in lab tests.

Each rock is included in place of the built-in's rock and run on `paper-compression` (E, nu, sigma_c) and
`paper-brazilian` (sigma_t) for seeds 1..N, one thread each. Prints every seed's figures, then the mean, the
sample standard deviation and the standard error (sd / sqrt(N)) of each, and checks them against the line

    # Built-in lab tests, seeds 1-20 (mean +- standard error): E = ... +- ... GPa, sigma_c = ... +- ... MPa, sigma_t = ... +- ... MPa

of the rock's header: each figure must agree within 2 combined standard errors (the stated and the measured
one; 95%). Exit status 1 if one does not, or if the line is missing. Figures in docs/calibration.md.

    python3 validation/calibrated_rocks.py [--seeds 20] [--rockdem build/rockdem] [--out /tmp/rockdem-calibrated-rocks]
                                           [--brazilian-fraction F] [ROCK.toml ...]

--brazilian-fraction F generates the Brazilian disc at solid fraction F instead of paper-brazilian's 0.87 (the
disc `rockdem calibrate --tensile-test brazilian` runs on paper-compression's specimen is at 0.8792, the
nominal fraction of 2100 discs in the 109 mm square). About 5 s of CPU per seed and rock (one compression, one
Brazilian test). A run whose summary.json exists in OUT is not run again.
"""
import argparse, glob, json, math, os, re, statistics, subprocess, sys

from rockdem_study import builtin_with_rock

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser()
ap.add_argument("--seeds", type=int, default=20, help="seeds 1..N (default 20)")
ap.add_argument("--rockdem", default=os.path.join(ROOT, "build", "rockdem"))
ap.add_argument("--out", default="/tmp/rockdem-calibrated-rocks")
ap.add_argument("--brazilian-fraction", type=float, default=None)
ap.add_argument("rocks", nargs="*")
a = ap.parse_args()
rocks = a.rocks or sorted(glob.glob(os.path.join(ROOT, "examples", "materials", "calibrated_*_2d.toml")))
os.makedirs(a.out, exist_ok=True)


def run(test, rock, seed):
    name = os.path.splitext(os.path.basename(rock))[0]
    tag = f"{name}-{test}" + (f"-f{a.brazilian_fraction}" if test == "brazilian" and a.brazilian_fraction else "")
    out = os.path.join(a.out, f"{tag}-seed{seed}")
    if not os.path.exists(os.path.join(out, "summary.json")):
        file = os.path.join(a.out, tag + ".toml")
        with open(file, "w") as f:
            f.write(builtin_with_rock(a.rockdem, "paper-" + test, rock))
        cmd = [a.rockdem, "run", file, "--threads", "1", "--quiet", "--out", out, "--set", f"specimen.seed={seed}"]
        if test == "brazilian" and a.brazilian_fraction:
            cmd += ["--set", f"specimen.solid_fraction={a.brazilian_fraction!r}"]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, env=dict(os.environ, OMP_NUM_THREADS="1"))
    return json.load(open(os.path.join(out, "summary.json")))["results"]


def stated(rock):
    """The figures of the rock's 'Built-in lab tests' header line: {key: (mean, se)} in SI units."""
    for line in open(rock):
        if line.startswith("# Built-in lab tests"):
            got = {}
            for key, unit, scale in (("E", "GPa", 1e9), ("sigma_c", "MPa", 1e6), ("sigma_t", "MPa", 1e6)):
                m = re.search(rf"\b{key} = ([0-9.]+) \+- ([0-9.]+) {unit}", line)
                if m:
                    got[key] = (float(m.group(1)) * scale, float(m.group(2)) * scale)
            return got
    return {}


failed = False
for rock in rocks:
    rows = []
    for s in range(1, a.seeds + 1):
        c, b = run("compression", rock, s), run("brazilian", rock, s)
        rows.append({"E": c["youngs_modulus"], "nu": c["poisson_ratio"], "sigma_c": c["peak_stress"], "sigma_t": b["tensile_strength"]})
    print(f"## {os.path.relpath(rock, ROOT)}: paper-compression and paper-brazilian, seeds 1-{a.seeds}"
          + (f", Brazilian disc at solid fraction {a.brazilian_fraction}" if a.brazilian_fraction else ""))
    print("\n| seed | E [GPa] | nu | sigma_c [MPa] | sigma_t Brazilian [MPa] |\n|---|---|---|---|---|")
    for s, r in enumerate(rows, 1):
        print(f"| {s} | {r['E']/1e9:.3f} | {r['nu']:.3f} | {r['sigma_c']/1e6:.2f} | {r['sigma_t']/1e6:.2f} |")
    want = stated(rock)
    print()
    if not want:
        print("no '# Built-in lab tests ...' line with E, sigma_c and sigma_t in the header: nothing to check against")
        failed = True
    for key, unit, scale in (("E", "GPa", 1e9), ("nu", "", 1), ("sigma_c", "MPa", 1e6), ("sigma_t", "MPa", 1e6)):
        v = [r[key] for r in rows]
        mean = statistics.mean(v)
        sd = statistics.stdev(v) if len(v) > 1 else 0.0
        se = sd / math.sqrt(len(v))
        line = f"{key} = {mean/scale:.4g} +- {se/scale:.2g} {unit} (standard error; sd {sd/scale:.2g}, {100*sd/abs(mean):.1f}%)"
        if key in want:
            m0, se0 = want[key]
            z = abs(mean - m0) / max(math.hypot(se, se0), 1e-300)
            ok = z <= 2
            line += f"; stated {m0/scale:.4g} +- {se0/scale:.2g}: {z:.1f} SE apart, {'agrees' if ok else 'DIFFERS'}"
            failed |= not ok
        print(line)
    print()
sys.exit(1 if failed else 0)
