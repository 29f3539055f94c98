#!/usr/bin/python3
"""The conical pick (built-in `cutting-3d-pick`) against Evans' point-attack formula and Goktan's variant.

    F_Evans  = 16 pi sigma_t^2 d^2 / (sigma_c cos^2(theta/2))                     (Evans 1984)
    F_Goktan = 4 pi sigma_t d^2 sin^2(theta/2 + psi) / cos(theta/2 + psi)         (Goktan 1997)

theta the pick's tip angle, psi = atan(tool_friction), d the depth of cut; sigma_t and sigma_c are the
scenario's rock_tensile_strength and rock_compressive_strength (the calibrated 3D rock's measured 13.4 and
42.5 MPa). One `rockdem sweep` over depths x attack angles x seeds; for each depth and attack angle the mean
over the seeds of the mean cutting force and of the ratios DEM / Evans and DEM / Goktan, with their sample
standard deviation and range. Writes OUT/pick_formulas.md (the table), OUT/pick_formulas.csv and the plot
(docs/images/pick_formulas.png unless --plot). Figures in docs/cutting.md, "The pick against Evans and Goktan".

    /usr/bin/python3 validation/pick_formulas.py            # reduced: 40 x 25 x 25 mm block, 12 mm of cut,
                                                            # depths 3, 5, 7 mm x attack 50, 65 deg x seeds 1-3
    /usr/bin/python3 validation/pick_formulas.py --full     # the built-in's 50 x 30 x 30 mm block and 20 mm of
                                                            # cut, depths 4, 8, 12 mm x attack 50, 60, 70 deg x 3 seeds
    options: --depths 0.003,0.005 --angles 50,65 --seeds 3 --rockdem build/rockdem --out DIR --plot FILE.png
             --reuse (tabulate OUT/sweep.json without running)

Reduced: 18 runs, about 3 minutes of CPU on one core. Full: 27 runs of about 1-2 minutes of CPU each.
One thread per run (OMP_NUM_THREADS=1 unless set).
"""
import argparse, csv, json, math, os, statistics, subprocess, sys

from rockdem_study import PICK_REDUCED, pm, stats

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
ap.add_argument("--full", action="store_true", help="the built-in's block and cut length, 3 depths x 3 angles")
ap.add_argument("--depths", help="depths of cut [m], comma-separated")
ap.add_argument("--angles", help="attack angles [deg], comma-separated")
ap.add_argument("--seeds", type=int, default=3, help="specimen seeds 1..N (default 3)")
ap.add_argument("--rockdem", default=os.path.join(ROOT, "build", "rockdem"))
ap.add_argument("--out", default=None, help="default runs/validation-pick-formulas[-full]")
ap.add_argument("--plot", default=os.path.join(ROOT, "docs", "images", "pick_formulas.png"))
ap.add_argument("--reuse", action="store_true", help="tabulate OUT/sweep.json, run nothing")
a = ap.parse_args()

depths = a.depths or ("0.004,0.008,0.012" if a.full else "0.003,0.005,0.007")
angles = a.angles or ("50,60,70" if a.full else "50,65")
out = a.out or os.path.join(ROOT, "runs", "validation-pick-formulas" + ("-full" if a.full else ""))
# The reduced case: a smaller block and a shorter cut than the built-in (50 x 30 x 30 mm, 20 mm of cut).
reduced = [] if a.full else [x for s in PICK_REDUCED for x in ("--set", s)]

if not a.reuse:
    env = dict(os.environ)
    env.setdefault("OMP_NUM_THREADS", "1")
    cmd = [a.rockdem, "sweep", "cutting-3d-pick", "--out", out,
           "--vary", "scenario.depth=" + depths, "--vary", "scenario.attack_angle_deg=" + angles,
           "--vary", "specimen.seed=" + ",".join(str(s) for s in range(1, a.seeds + 1))] + reduced
    print(" ".join(cmd), file=sys.stderr)
    subprocess.run(cmd, check=True, env=env)

rows = json.load(open(os.path.join(out, "sweep.json")))
for r in rows:
    if r["status"] != "completed":
        sys.exit(f"error: {r['run']}: status {r['status']}")


groups = {}
for r in rows:
    groups.setdefault((float(r["scenario.depth"]), float(r["scenario.attack_angle_deg"])), []).append(r)
table = []
for (d, attack), g in sorted(groups.items()):
    evans, goktan = g[0]["evans_point_attack_force"], g[0]["goktan_force"]
    mean = stats([r["mean_cutting_force"] for r in g])
    table.append({
        "depth_mm": d * 1e3, "attack_deg": attack, "seeds": len(g), "particles": round(statistics.fmean(r["particles"] for r in g)),
        "mean_force": mean, "peak_force": stats([r["peak_cutting_force"] for r in g]),
        "evans": evans, "goktan": goktan,
        "over_evans": stats([r["mean_cutting_force"] / evans for r in g]),
        "over_goktan": stats([r["mean_cutting_force"] / goktan for r in g]),
        "peak_over_evans": stats([r["peak_cutting_force"] / evans for r in g]),
        # The force before each chip (mean_chip_peak_force), over the runs that had a chip.
        "chip_over_evans": stats([r["mean_chip_peak_force"] / evans for r in g if "mean_chip_peak_force" in r] or [math.nan]),
        "runs_with_chips": sum("mean_chip_peak_force" in r for r in g),
    })

# The depth exponent n of the mean force (least squares of log F on log d), per attack angle: the formulas' is 2.
exponents = {}
for attack in sorted({t["attack_deg"] for t in table}):
    pts = [(math.log(t["depth_mm"]), math.log(t["mean_force"][0])) for t in table if t["attack_deg"] == attack]
    if len(pts) >= 2:
        mx = statistics.fmean(p[0] for p in pts); my = statistics.fmean(p[1] for p in pts)
        exponents[attack] = sum((x - mx) * (y - my) for x, y in pts) / sum((x - mx) ** 2 for x, _ in pts)

first = rows[0]
lines = [
    f"sigma_t = {first['rock_tensile_strength'] / 1e6:.4g} MPa, sigma_c = {first['rock_compressive_strength'] / 1e6:.4g} MPa "
    f"(scenario.rock_tensile_strength / rock_compressive_strength), tip angle {first['pick_tip_angle_deg']:.4g} deg, "
    f"psi = atan(tool_friction) = {first['goktan_friction_angle_deg']:.4g} deg; {a.seeds} seeds; mean +- sd (min-max)",
    "",
    "| depth [mm] | attack [deg] | spheres | mean F_c [kN] | peak F_c [kN] | Evans [kN] | Goktan [kN] | mean / Evans | mean / Goktan | peak / Evans | force before a chip / Evans (runs with chips) |",
    "|---|---|---|---|---|---|---|---|---|---|---|",
]


for t in table:
    lines.append(f"| {t['depth_mm']:.3g} | {t['attack_deg']:.3g} | {t['particles']} | {pm(t['mean_force'], 1e-3)} | "
                 f"{pm(t['peak_force'], 1e-3)} | {t['evans'] / 1e3:.3g} | {t['goktan'] / 1e3:.3g} | {pm(t['over_evans'])} | "
                 f"{pm(t['over_goktan'])} | {pm(t['peak_over_evans'])} | {pm(t['chip_over_evans'])} ({t['runs_with_chips']}) |")
lines.append("")
for attack, n in exponents.items():
    lines.append(f"attack {attack:.3g} deg: mean F_c ~ d^{n:.2f} (both formulas: d^2)")
all_e = [r["mean_cutting_force"] / r["evans_point_attack_force"] for r in rows]
all_g = [r["mean_cutting_force"] / r["goktan_force"] for r in rows]
lines.append(f"all {len(rows)} runs: mean / Evans {statistics.fmean(all_e):.3g} (range {min(all_e):.3g}-{max(all_e):.3g}), "
             f"mean / Goktan {statistics.fmean(all_g):.3g} (range {min(all_g):.3g}-{max(all_g):.3g})")
text = "\n".join(lines) + "\n"
print(text)
open(os.path.join(out, "pick_formulas.md"), "w").write(text)
with open(os.path.join(out, "pick_formulas.csv"), "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["depth [m]", "attack_angle [deg]", "seeds", "mean_cutting_force [N]", "sd [N]", "peak_cutting_force [N]", "sd [N]",
                "evans_point_attack_force [N]", "goktan_force [N]", "mean/evans", "sd", "mean/goktan", "sd"])
    for t in table:
        w.writerow([t["depth_mm"] / 1e3, t["attack_deg"], t["seeds"], t["mean_force"][0], t["mean_force"][1], t["peak_force"][0],
                    t["peak_force"][1], t["evans"], t["goktan"], t["over_evans"][0], t["over_evans"][1], t["over_goktan"][0],
                    t["over_goktan"][1]])

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
attacks = sorted({t["attack_deg"] for t in table})
markers = "osD^v"
for k, attack in enumerate(attacks):
    ts = [t for t in table if t["attack_deg"] == attack]
    d = [t["depth_mm"] for t in ts]
    style = dict(marker=markers[k % 5], capsize=3, color=f"C{k}")
    ax[0].errorbar(d, [t["mean_force"][0] / 1e3 for t in ts], yerr=[t["mean_force"][1] / 1e3 for t in ts],
                   label=f"DEM mean, attack {attack:g}°", **style)
    ax[0].errorbar(d, [t["peak_force"][0] / 1e3 for t in ts], yerr=[t["peak_force"][1] / 1e3 for t in ts], linestyle=":",
                   mfc="none", label=f"DEM peak, attack {attack:g}°", **style)
    ax[1].errorbar(d, [t["over_evans"][0] for t in ts], yerr=[t["over_evans"][1] for t in ts],
                   label=f"DEM mean / Evans, attack {attack:g}°", **style)
    ax[1].errorbar(d, [t["over_goktan"][0] for t in ts], yerr=[t["over_goktan"][1] for t in ts], linestyle="--", mfc="none",
                   label=f"DEM mean / Goktan, attack {attack:g}°", **style)
ts = [t for t in table if t["attack_deg"] == attacks[0]]
dd = [t["depth_mm"] for t in ts]
ax[0].plot(dd, [t["evans"] / 1e3 for t in ts], "k-", label="Evans (1984)")
ax[0].plot(dd, [t["goktan"] / 1e3 for t in ts], "k--", label="Goktan (1997)")
ax[0].set_xscale("log"); ax[0].set_yscale("log")
ax[0].set_xticks(dd, [f"{x:g}" for x in dd]); ax[0].minorticks_off()
ax[0].set_xlabel("depth of cut d [mm]"); ax[0].set_ylabel("cutting force [kN]")
ax[0].set_title("Cutting force against the point-attack formulas")
ax[0].legend(fontsize=8)
ax[1].set_xticks(dd, [f"{x:g}" for x in dd])
ax[1].set_xlabel("depth of cut d [mm]"); ax[1].set_ylabel("mean force ratio")
ax[1].set_title(f"DEM mean / formula ({a.seeds} seeds, mean ± sd)")
ax[1].set_ylim(bottom=0)
ax[1].legend(fontsize=8)
for x in ax:
    x.grid(True, which="both", alpha=0.3)
fig.tight_layout()
os.makedirs(os.path.dirname(os.path.abspath(a.plot)), exist_ok=True)
fig.savefig(a.plot, dpi=110)
print(f"plot: {a.plot}; table: {os.path.join(out, 'pick_formulas.md')}")
