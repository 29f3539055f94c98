#!/usr/bin/python3
"""Cut a calibrated rock with the 2D wedge (`paper-cutting`) and the 3D pick (`cutting-3d-pick`), over seeds.

Each built-in is run with its rock replaced by a material include (`include = [ROCK]`, as in
examples/cutting_2d_calibrated.toml) for every seed, and the mean and peak cutting force, the mean and peak normal
force and the specific energy (tool work / removed volume) are tabulated, mean ± sd (min-max) over the seeds,
beside the analytical forces:

    2D wedge: Evans (1965)      F_c = 2 sigma_t d w sin(theta) / (1 - sin(theta)), theta = (90 - alpha)/2
              Nishimatsu (1972) F_c = 2 tau_u d w cos(phi) / ((n + 1)(1 - sin(phi_rt + phi - alpha)))
              (`rockdem formula evans` / `rockdem formula nishimatsu`, src/analysis/analytical)
    3D pick:  Evans (1984)      F_c = 16 pi sigma_t^2 d^2 / (sigma_c cos^2(theta/2)), theta the tip angle
              (the run's summary.json, evans_point_attack_force, from src/analysis/analytical)

sigma_t, sigma_c (and phi for Nishimatsu) are the rock's: from --sigma-t/--sigma-c/--friction-angle, else from the
include's header (the '# Built-in lab tests ...' line, else the first line giving 'sigma_c = X MPa' and
'sigma_t = Y MPa'; phi from a 'phi = Z deg'); without a phi, Nishimatsu's phi is derived from sigma_c and sigma_t
(--phi-from: the paper's arctan formula, the default, or Mohr-Coulomb's asin((sc - st)/(sc + st))). Each run is given these strengths
(scenario.rock_tensile_strength, rock_compressive_strength) so its own Evans figures agree.

Sizes (one thread per run):
  reduced  2D: a 70 x 70 mm square of 866 discs (the built-in's radii and solid fraction), 15 mm deep, 30 mm of cut
           (about 10 s); 3D: a 40 x 25 x 25 mm block, 8 mm deep, 12 mm of cut (pick_formulas.py's, about 40 s)
  full     the built-ins' sizes: 2D the 109 mm square, 30 mm deep, the whole specimen's length; 3D the 50 x 30 x 30 mm
           block, 20 mm of cut
Forces in 2D are per metre of tool width (N/m), in 3D in N; the specific energy in MJ/m^3 (= MPa).

Writes OUT/rock_cutting.md (the tables), OUT/rock_cutting.csv (one row per run, then the mean and sd rows) and each
run's folder OUT/<2d|3d>-seed<N>/ (summary.json, history.csv, ...). Figures in docs/cutting.md,
"Cutting a calibrated rock".
"""
import argparse, concurrent.futures, csv, json, math, os, subprocess, sys

from rockdem_study import (PICK_REDUCED, ROCKDEM, ROOT, builtin_with_rock, check_rockdem, fail, pm, rock_header,
                           run_rockdem, stats)

MATERIALS = os.path.join(ROOT, "examples", "materials")
BUILTIN = {2: "paper-cutting", 3: "cutting-3d-pick"}
# The reduced 2D wedge: the built-in's 109 mm square of 2100 discs shrunk to 70 mm at the same solid fraction
# (2100 x (70/109)^2 = 866 discs), half the depth, 30 mm of cut.
WEDGE_REDUCED = ["specimen.size=[0.07,0.07]", "specimen.count=866", "scenario.depth=0.015", "scenario.cut_length=0.03"]
REDUCED = {2: WEDGE_REDUCED, 3: PICK_REDUCED}
QUIET = ["output.vtk_interval=0", "output.snapshot_times=[]"]  # no ParaView frames or snapshot pictures


def values(text, option):
    """'X' or 'X,Y' (Pa or deg) -> (2D value, 3D value); None for no option."""
    if text is None:
        return None, None
    try:
        v = [float(x) for x in text.split(",")]
    except ValueError:
        fail(f"{option}: '{text}' is not a number or two comma-separated numbers (2D,3D)")
    if len(v) not in (1, 2) or not all(x > 0 and math.isfinite(x) for x in v):
        fail(f"{option}: '{text}': give one positive number (both rocks) or two (2D,3D)")
    return v[0], v[-1]


def parse():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0], epilog=__doc__.split("\n", 2)[2],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rock-2d", default=os.path.join(MATERIALS, "granite_2d.toml"),
                    help="the 2D rock: a material include (default examples/materials/granite_2d.toml)")
    ap.add_argument("--rock-3d", default=os.path.join(MATERIALS, "granite_3d.toml"),
                    help="the 3D rock: a material include (default examples/materials/granite_3d.toml)")
    ap.add_argument("--seeds", default="1,2,3", help="specimen seeds, comma-separated (default 1,2,3)")
    ap.add_argument("--size", choices=("reduced", "full"), default="reduced", help="reduced (default) or full")
    ap.add_argument("--sigma-t", help="sigma_t [Pa]: one value for both rocks or 2D,3D (default: the include's header)")
    ap.add_argument("--sigma-c", help="sigma_c [Pa]: one value for both rocks or 2D,3D (default: the include's header)")
    ap.add_argument("--friction-angle", type=float, help="phi [deg] of the 2D rock for Nishimatsu (default: the "
                    "header's, else derived from sigma_c and sigma_t by the paper's formula)")
    ap.add_argument("--phi-from", choices=("paper", "mohr-coulomb"), default="paper", help="without a phi: derive it "
                    "from sigma_c and sigma_t by the paper's arctan formula (default) or Mohr-Coulomb's asin")
    ap.add_argument("--jobs", type=int, default=1, help="runs at a time, one thread each (default 1)")
    ap.add_argument("--rockdem", default=ROCKDEM, help="the program (default build/rockdem)")
    ap.add_argument("--out", help="output folder (default runs/rock-cutting-SIZE-<2D rock's name>)")
    ap.add_argument("--reuse", action="store_true", help="do not rerun a run whose summary.json is in OUT")
    a = ap.parse_args()
    try:
        a.seeds = [int(s) for s in a.seeds.split(",")]
    except ValueError:
        fail(f"--seeds: '{a.seeds}' is not a comma-separated list of integers")
    if not a.seeds or min(a.seeds) < 0 or len(set(a.seeds)) != len(a.seeds):
        fail(f"--seeds: give distinct non-negative integers")
    if a.friction_angle is not None and not 0 <= a.friction_angle < 90:
        fail(f"--friction-angle: {a.friction_angle} is outside [0, 90) deg")
    if a.jobs < 1:
        fail(f"--jobs: {a.jobs} is below 1")
    check_rockdem(a.rockdem)
    return a


def rock_strengths(a):
    """{2: {...}, 3: {...}}: each rock's file, sigma_t, sigma_c, phi_deg (2D; None: derived) and where they came from."""
    st, sc = values(a.sigma_t, "--sigma-t"), values(a.sigma_c, "--sigma-c")
    rocks = {}
    for k, (d, path, option) in enumerate(((2, a.rock_2d, "--rock-2d"), (3, a.rock_3d, "--rock-3d"))):
        if not os.path.isfile(path):
            fail(f"{option}: '{path}': no such file (a material include with [[materials]] and [[interactions]], "
                 f"like examples/materials/calibrated_sandstone_{d}d.toml)")
        h = rock_header(path)
        r = dict(file=os.path.abspath(path), sigma_t=st[k] or h.get("sigma_t"), sigma_c=sc[k] or h.get("sigma_c"))
        for key, opt in (("sigma_t", "--sigma-t"), ("sigma_c", "--sigma-c")):
            if r[key] is None:
                fail(f"{path}: its header states no '{key} = X MPa' (a calibrated rock's comment line); give {opt}")
        r["source"] = "options" if st[k] and sc[k] else (f"header: {h['line']}" if not (st[k] or sc[k]) else
                                                          f"options and header: {h['line']}")
        r["phi_deg"] = a.friction_angle if a.friction_angle is not None else h.get("phi_deg") if d == 2 else None
        rocks[d] = r
    return rocks


def formula(a, name, r, res):
    """`rockdem formula evans|nishimatsu` at the run's depth and rake angle: the force [N per m of width]."""
    cmd = [a.rockdem, "formula", name, "--tensile-strength", repr(r["sigma_t"]), "--depth", repr(res["depth"]),
           "--rake", repr(res["rake_angle_deg"]), "--json"]
    if name == "nishimatsu":
        cmd += ["--compressive-strength", repr(r["sigma_c"]), "--rock-tool-friction", repr(res["tool_friction"])]
        cmd += ["--friction-angle", repr(r["phi_deg"])] if r["phi_deg"] is not None else ["--phi-from", a.phi_from]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        fail(f"{' '.join(cmd)}: {p.stderr.strip()}", p.returncode)
    return json.loads(p.stdout)


def scenario_file(a, out, d, r):
    """OUT/cutting_<d>d.toml: the built-in with the rock r included (written once, before the runs start)."""
    os.makedirs(out, exist_ok=True)
    toml = os.path.join(out, f"cutting_{d}d.toml")
    with open(toml, "w") as f:
        f.write(builtin_with_rock(a.rockdem, BUILTIN[d], r["file"]))
    return toml


def run_one(a, out, toml, d, r, seed):
    """One run of the 2D wedge (d = 2) or the 3D pick (d = 3) on rock r: its summary.json results."""
    sets = (REDUCED[d] if a.size == "reduced" else []) + QUIET + [
        f"specimen.seed={seed}", f"scenario.rock_tensile_strength={r['sigma_t']!r}",
        f"scenario.rock_compressive_strength={r['sigma_c']!r}"]
    s = run_rockdem(a.rockdem, ["run", toml, "--threads", "1"] + [x for v in sets for x in ("--set", v)],
                    os.path.join(out, f"{d}d-seed{seed}"), a.reuse, f"\n(the scenario {toml} includes the rock {r['file']})")
    if s["status"] != "completed":
        fail(f"{out}/{d}d-seed{seed}: status {s['status']}", 1)
    res = dict(s["results"], particles=s["particles"], wall_seconds=s["wall_seconds"],
               tool_friction=s["inputs"]["scenario.tool_friction"] if isinstance(s["inputs"], dict) else None)
    return res


# The columns of the tables: (key, heading, scale to the table's unit).
QUANTITIES = [("mean_cutting_force", "mean F_c", 1), ("peak_cutting_force", "peak F_c", 1),
              ("mean_normal_force", "mean F_n", 1), ("peak_normal_force", "peak F_n", 1),
              ("mean_chip_peak_force", "F_c before a chip", 1), ("specific_energy", "specific energy [MJ/m^3]", 1e-6)]


def value(results, key):
    """A figure of a run's results; NaN where the run has none (mean_chip_peak_force without a chip)."""
    v = results.get(key)
    return math.nan if v is None else v


def main():
    a = parse()
    rocks = rock_strengths(a)
    name = os.path.splitext(os.path.basename(a.rock_2d))[0]
    out = os.path.abspath(a.out or os.path.join(ROOT, "runs", f"rock-cutting-{a.size}-{name}"))
    jobs = [(d, seed) for d in (2, 3) for seed in a.seeds]
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        tomls = {d: scenario_file(a, out, d, rocks[d]) for d in (2, 3)}
        results = dict(zip(jobs, pool.map(lambda j: run_one(a, out, tomls[j[0]], j[0], rocks[j[0]], j[1]), jobs)))

    lines, rows = [f"# Cutting a calibrated rock ({a.size} size, seeds {','.join(map(str, a.seeds))})", ""], []
    for d in (2, 3):
        r, runs = rocks[d], [results[(d, s)] for s in a.seeds]
        first = runs[0]
        unit, scale = ("MN/m", 1e-6) if d == 2 else ("kN", 1e-3)
        refs = {}
        if d == 2:
            # The tool friction is the built-in's mu^rt: summary.json's inputs (tool_friction) when it lists values.
            if first["tool_friction"] is None:
                fail("summary.json has no inputs['scenario.tool_friction'] for Nishimatsu's phi_rt", 1)
            ev, ni = formula(a, "evans", r, first), formula(a, "nishimatsu", r, first)
            if not math.isclose(ev["force"], first["evans_force"], rel_tol=1e-9):
                fail(f"rockdem formula evans gives {ev['force']} N/m, the run's summary.json {first['evans_force']}", 1)
            if r["phi_deg"] is None:  # the run's summary.json has Nishimatsu with the derived phi, too
                own = first["nishimatsu_force" if a.phi_from == "paper" else "nishimatsu_force_mohr_coulomb"]
                if not math.isclose(ni["force"], own, rel_tol=1e-9):
                    fail(f"rockdem formula nishimatsu gives {ni['force']} N/m, the run's summary.json {own}", 1)
            refs["Evans (1965)"] = ev["force"]
            refs[f"Nishimatsu (1972), phi = {ni['friction_angle_deg']:.1f} deg ({ni['friction_angle_source']})"] = ni["force"]
        else:
            refs[f"Evans point attack (1984), tip angle {first['pick_tip_angle_deg']:g} deg"] = first["evans_point_attack_force"]
        tool = (f"wedge, rake {first['rake_angle_deg']:.3g} deg, {first['depth'] * 1e3:g} mm deep" if d == 2 else
                f"pick, tip angle {first['pick_tip_angle_deg']:g} deg, attack {first['attack_angle_deg']:g} deg, "
                f"{first['depth'] * 1e3:g} mm deep, groove {first['width'] * 1e3:.1f} mm wide at the surface")
        lines += [f"## {d}D: {BUILTIN[d]} on {os.path.relpath(r['file'], ROOT)}", "",
                  f"{tool}, {first['cut_length'] * 1e3:.3g} mm of cut, {round(stats([x['particles'] for x in runs])[0])} "
                  f"particles; sigma_t = {r['sigma_t'] / 1e6:.4g} MPa, sigma_c = {r['sigma_c'] / 1e6:.4g} MPa ({r['source']}). "
                  f"Forces in {unit}{' (per metre of tool width)' if d == 2 else ''}; mean ± sd (min-max) over "
                  f"{len(runs)} seed{'s' if len(runs) > 1 else ''}.", "",
                  "| quantity | DEM | " + " | ".join(f"DEM / {k}" for k in refs) + " |",
                  "|---|---|" + "---|" * len(refs)]
        for key, head, s in QUANTITIES:
            v = [value(x, key) for x in runs]
            if key == "mean_chip_peak_force":  # over the runs that had a chip
                v = [x for x in v if not math.isnan(x)] or [math.nan]
                head += f" ({sum(value(x, key) == value(x, key) for x in runs)} of {len(runs)} runs)"
            if key == "specific_energy":
                lines.append(f"| {head} | {pm(stats(v), s)} |" + " |" * len(refs))
                lines.append(f"| specific energy / sigma_c | {pm(stats([x / r['sigma_c'] for x in v]))} |" + " |" * len(refs))
                continue
            # The formulas give the cutting force: the normal force is not set beside them.
            ratios = [pm(stats([x / f for x in v])) if "cutting" in key or "chip" in key else "" for f in refs.values()]
            lines.append(f"| {head} [{unit}] | {pm(stats(v), scale)} | " + " | ".join(ratios) + " |")
        lines += [""] + [f"- {k}: {f * scale:.4g} {unit}" for k, f in refs.items()]
        lines += [f"- failure modes: {', '.join(x['failure_mode'] for x in runs)}; chips per run: "
                  f"{', '.join(str(x['chip_count']) for x in runs)}; tool travel at the peak force [mm]: "
                  + ", ".join(f"{x['tool_travel_at_peak'] * 1e3:.2g}" for x in runs),
                  f"- wall time per run: {pm(stats([x['wall_seconds'] for x in runs]), 1, 2)} s", ""]
        for seed, x in zip(a.seeds, runs):
            rows.append([d, seed] + [value(x, k) for k, _, _ in QUANTITIES] + list(refs.values())[:2]
                        + [math.nan] * (2 - len(refs)) + [r["sigma_t"], r["sigma_c"], x["depth"], x["cut_length"]])
        for label, i in (("mean", 0), ("sd", 1)):
            rows.append([d, label] + [stats([value(x, k) for x in runs if value(x, k) == value(x, k)] or [math.nan])[i]
                                      for k, _, _ in QUANTITIES]
                        + ([""] * 6))
    text = "\n".join(lines)
    os.makedirs(out, exist_ok=True)
    open(os.path.join(out, "rock_cutting.md"), "w").write(text)
    with open(os.path.join(out, "rock_cutting.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["dimension", "seed"] + [f"{k} [{'J/m^3' if k == 'specific_energy' else 'N/m (2D), N (3D)'}]"
                                            for k, _, _ in QUANTITIES]
                   + ["reference_1 [N/m (2D: Evans), N (3D: Evans point attack)]", "reference_2 [N/m] (2D: Nishimatsu)",
                      "sigma_t [Pa]", "sigma_c [Pa]", "depth [m]", "cut_length [m]"])
        w.writerows(rows)
    print(text)
    print(f"tables: {os.path.join(out, 'rock_cutting.md')}, {os.path.join(out, 'rock_cutting.csv')}")


if __name__ == "__main__":
    main()
