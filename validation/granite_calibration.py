#!/usr/bin/env python3
"""What raises sigma_c/sigma_t of the bonded-particle rock: the interaction range gamma, R_t/R_n and mu.

Runs the simulated laboratory tests for every combination of the values given and prints one Markdown table
row per combination, the mean over the seeds (docs/rock_models.md, "Interaction range"):

- 2D: the built-in `paper-compression` (E, nu, sigma_c) and `paper-brazilian` (sigma_t) set-ups, the paper's
  109 mm specimen of about 2100 discs and its 109 mm disc, with `[specimen] interaction_range = gamma`;
- 3D: the 30 mm box of about 1900 spheres that `rockdem calibrate --dimension 3` starts from, in compression
  and in direct tension (rockdem has no 3D Brazilian test).

The rock is the built-in's (2D: k_n = k_t = 20 GPa, R_n = 0.1 MN/m; 3D: k_n = k_t = 5e7 N/m, R_n = 100 N),
with R_t = ratio x R_n and the friction coefficient mu (--kn, --rn: other k_n = k_t and R_n). sigma_c/sigma_t is what the parameters' ratios decide
(docs/calibration.md, "Method"); k_n and R_n then scale E and the strength level.

    python3 validation/granite_calibration.py [--dimension 2|3] [--gamma 1.0,1.2,1.4,1.6] [--ratio 10]
        [--mu 0.839] [--kn K] [--rn R] [--set KEY=VALUE --tag NAME] [--seeds 3] [--size-factor 1] [--jobs 2] [--rockdem build/rockdem] [--out DIR]

--ratio 0 leaves R_t out, for another contact model given by --set (its keys, docs/scenario_format.md); the
--tag names those overrides in OUT. --size-factor f < 1 shrinks the specimens (side x f, particle count x f^D) for a quick look. About 3-10 s of
CPU per 2D test at full size and 10-40 s per 3D test (more with gamma, which adds bonds). A run whose
summary.json exists in OUT is not run again.
"""
import argparse, concurrent.futures, itertools, json, os, statistics, subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser()
ap.add_argument("--dimension", type=int, choices=(2, 3), default=2)
ap.add_argument("--gamma", default="1.0,1.2,1.4,1.6", help="interaction ranges, comma separated")
ap.add_argument("--ratio", default="10", help="R_t/R_n values, comma separated")
ap.add_argument("--mu", default="0.839", help="friction coefficients, comma separated")
ap.add_argument("--seeds", type=int, default=3, help="seeds 1..N")
ap.add_argument("--kn", type=float, default=None, help="k_n = k_t (default: the built-in's, 2D 2e10 Pa, 3D 5e7 N/m)")
ap.add_argument("--rn", type=float, default=None, help="R_n (default: the built-in's, 2D 1e5 N/m, 3D 100 N)")
ap.add_argument("--size-factor", type=float, default=1.0)
ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                help="a further override of every run (repeatable), e.g. interactions[0].model=\"parallel_bond\"")
ap.add_argument("--tag", default="", help="a name for the --set overrides in OUT's folder names")
ap.add_argument("--jobs", type=int, default=2)
ap.add_argument("--rockdem", default=os.path.join(ROOT, "build", "rockdem"))
ap.add_argument("--out", default="/tmp/rockdem-granite-study")
a = ap.parse_args()
os.makedirs(a.out, exist_ok=True)

ROCK_3D = """
[simulation]
dimension = 3
time_step = "auto"
output_interval = 200

[scenario]
type = "{test}"
loading_speed = 0.05
stop_fraction = {stop}

[[materials]]
name = "rock"
density = 2650.0
translational_damping = 0.2
rotational_damping = 0.2

[[interactions]]
materials = ["rock", "rock"]
normal_stiffness = 5e7
shear_stiffness = 5e7
friction_coefficient = 0.839
bond_tensile_strength = 100.0
bond_shear_strength = 1000.0

[specimen]
material = "rock"
shape = "box"
size = [0.03, 0.03, 0.03]
radius_min = 0.001
radius_max = 0.0015
solid_fraction = 0.6
seed = 1
"""


def scenario_file(test):
    """The set-up of one test as a file in OUT (2D: the built-in, 3D: calibrate's box)."""
    path = os.path.join(a.out, f"{a.dimension}d-{test}" + (f"-{a.tag}" if a.tag else "") + ".toml")
    if a.dimension == 2:
        text = subprocess.run([a.rockdem, "show", "paper-" + test], check=True, capture_output=True, text=True).stdout
    else:
        text = ROCK_3D.format(test=test, stop=0.5 if test == "tension" else 0.7)
    if any("parallel_bond" in x for x in a.set):  # R_t is the brittle law's: the parallel bond refuses it
        text = "\n".join(l for l in text.splitlines() if not l.startswith("bond_shear_strength")) + "\n"
    with open(path, "w") as f:
        f.write(text)
    return path


def size_overrides(test):
    f = a.size_factor
    if f == 1.0:
        return []
    if a.dimension == 2 and test == "brazilian":
        return [f"specimen.size=[{0.109 * f!r}]"]
    if a.dimension == 2:
        return [f"specimen.size=[{0.109 * f!r}, {0.109 * f!r}]", f"specimen.count={max(50, round(2100 * f * f))}"]
    return [f"specimen.size=[{0.03 * f!r}, {0.03 * f!r}, {0.03 * f!r}]"]


def run(test, gamma, ratio, mu, seed):
    rn = a.rn or (1e5 if a.dimension == 2 else 100.0)
    tag = f"{a.dimension}d-{test}-g{gamma}-r{ratio}-mu{mu}-f{a.size_factor}" + (f"-kn{a.kn:g}" if a.kn else "") + (f"-rn{a.rn:g}" if a.rn else "") + (f"-{a.tag}" if a.tag else "") + f"-s{seed}"
    out = os.path.join(a.out, tag)
    if not os.path.exists(os.path.join(out, "summary.json")):
        sets = [f"specimen.seed={seed}", f"specimen.interaction_range={gamma}", f"interactions[0].friction_coefficient={mu}"] + size_overrides(test)
        if ratio > 0:  # the brittle law's R_t (--ratio 0: another model, set by --set)
            sets.append(f"interactions[0].bond_shear_strength={ratio * rn!r}")
        if a.rn:
            sets.append(f"interactions[0].bond_tensile_strength={a.rn!r}")
        if a.kn:
            sets += [f"interactions[0].normal_stiffness={a.kn!r}", f"interactions[0].shear_stiffness={a.kn!r}"]
        sets += a.set
        cmd = [a.rockdem, "run", scenario_file(test), "--threads", "1", "--quiet", "--out", out]
        for s in sets:
            cmd += ["--set", s]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, env=dict(os.environ, OMP_NUM_THREADS="1"))
    return json.load(open(os.path.join(out, "summary.json")))


tension = "brazilian" if a.dimension == 2 else "tension"
floats = lambda s: [float(x) for x in s.split(",")]
cases = list(itertools.product(floats(a.gamma), floats(a.ratio), floats(a.mu)))
jobs = {}
with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
    for case in cases:
        for seed in range(1, a.seeds + 1):
            for test in ("compression", tension):
                jobs[(case, seed, test)] = pool.submit(run, test, *case, seed)

print(f"{a.dimension}D, seeds 1-{a.seeds}, size factor {a.size_factor} (mean over the seeds; sd of sigma_c/sigma_t)\n")
print("| gamma | R_t/R_n | mu | coordination | E [GPa] | nu | sigma_c [MPa] | sigma_t [MPa] | sigma_c/sigma_t | sd |")
print("|---|---|---|---|---|---|---|---|---|---|")
for case in cases:
    e, nu, sc, st, q, z = [], [], [], [], [], []
    for seed in range(1, a.seeds + 1):
        c, t = jobs[(case, seed, "compression")].result(), jobs[(case, seed, tension)].result()
        r, rt = c["results"], t["results"]
        e.append(r["youngs_modulus"]), nu.append(r["poisson_ratio"]), sc.append(r["peak_stress"]), st.append(rt["peak_stress"])
        q.append(r["peak_stress"] / rt["peak_stress"])
        z.append(c["specimen"]["coordination_number"])
    sd = statistics.stdev(q) if len(q) > 1 else float("nan")
    m = statistics.mean
    print(f"| {case[0]:g} | {case[1]:g} | {case[2]:g} | {m(z):.2f} | {m(e)/1e9:.2f} | {m(nu):.3f} | {m(sc)/1e6:.1f} | {m(st)/1e6:.2f} | "
          f"{m(q):.2f} | {sd:.2f} |")
