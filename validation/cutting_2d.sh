#!/usr/bin/env bash
# Validation of the paper's 2D cutting case (issue 5): the built-in paper-cutting run, its spread over
# specimen seeds, its sensitivity to the time step, and a sweep of rake angle and depth of cut against
# Evans (1) and Nishimatsu (2). Long: about 5-15 minutes on one core. Results: runs/validation-cutting/.
#   bash validation/cutting_2d.sh [seeds|calibrated|timestep|sweep|all]
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-all}
bin=${ROCKDEM_BIN:-./build/rockdem}
[ -x "$bin" ] || bash scripts/build.sh
out=runs/validation-cutting
mkdir -p "$out"
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}

summarise() {  # folder... -> one line each: seed/label, peak, time of peak, mean, chips, seconds
  python3 - "$@" <<'PY'
import json, sys, statistics
rows = []
for d in sys.argv[1:]:
    s = json.load(open(d + "/summary.json")); r = s["results"]
    rows.append((d, r["peak_cutting_force"], r["time_of_peak"], r["mean_cutting_force"], r["peak_normal_force"],
                 len(r["chips"]), s["wall_seconds"], s["particle_steps_per_second"]))
print("| run | peak F_c [MN/m] | t at peak [ms] | mean F_c [MN/m] | peak F_n [MN/m] | chips | wall s | particle-steps/s |")
print("|---|---|---|---|---|---|---|---|")
for d, p, t, m, n, c, w, ps in rows:
    print(f"| {d} | {p/1e6:.3f} | {t*1e3:.2f} | {m/1e6:.3f} | {n/1e6:.3f} | {c} | {w:.1f} | {ps:.3g} |")
if len(rows) > 1:
    peaks = [r[1] for r in rows]; means = [r[3] for r in rows]
    print(f"\npeak: mean {statistics.mean(peaks)/1e6:.3f} MN/m, standard deviation {statistics.stdev(peaks)/1e6:.3f} "
          f"({100*statistics.stdev(peaks)/statistics.mean(peaks):.0f}%); mean force: mean {statistics.mean(means)/1e6:.3f}, "
          f"standard deviation {statistics.stdev(means)/1e6:.3f} ({100*statistics.stdev(means)/statistics.mean(means):.0f}%)")
PY
}

if [ "$what" = seeds ] || [ "$what" = all ]; then
  dirs=()
  for seed in 1 2 3 4 5; do
    "$bin" run paper-cutting --quiet --out "$out/seed$seed" --set specimen.seed=$seed
    dirs+=("$out/seed$seed")
  done
  summarise "${dirs[@]}" | tee "$out/seeds.md"
fi
if [ "$what" = calibrated ] || [ "$what" = all ]; then
  # The same case on the calibrated sandstone (examples/materials/calibrated_sandstone_2d.toml).
  dirs=()
  for seed in 1 2 3 4 5; do
    "$bin" run examples/cutting_2d_calibrated.toml --quiet --out "$out/calibrated-seed$seed" --set specimen.seed=$seed
    dirs+=("$out/calibrated-seed$seed")
  done
  summarise "${dirs[@]}" | tee "$out/calibrated.md"
fi
if [ "$what" = timestep ] || [ "$what" = all ]; then
  # Halving the time step (safety 0.8 -> 0.4 of the critical estimate), on the paper's rock and the calibrated one.
  for safety in 0.8 0.4; do
    "$bin" run paper-cutting --quiet --out "$out/safety$safety" --set simulation.time_step_safety=$safety
    "$bin" run examples/cutting_2d_calibrated.toml --quiet --out "$out/calibrated-safety$safety" \
        --set simulation.time_step_safety=$safety
  done
  summarise "$out/safety0.8" "$out/safety0.4" | tee "$out/timestep.md"
  summarise "$out/calibrated-safety0.8" "$out/calibrated-safety0.4" | tee -a "$out/timestep.md"
fi
if [ "$what" = sweep ] || [ "$what" = all ]; then
  "$bin" sweep examples/cutting_2d_calibrated.toml --quiet --out "$out/sweep-rake" --vary scenario.rake_angle_deg=-10,0,10,20,30,40
  "$bin" sweep examples/cutting_2d_calibrated.toml --quiet --out "$out/sweep-depth" --vary scenario.depth=0.005,0.01,0.02,0.03,0.04 \
      --set scenario.cut_length=0.035
  python3 - "$out" <<'PY'
import csv, sys
out = sys.argv[1]
for name, key in (("sweep-rake", "scenario.rake_angle_deg"), ("sweep-depth", "scenario.depth")):
    rows = list(csv.DictReader(open(f"{out}/{name}/sweep.csv")))
    print(f"\n| {key} | peak F_c [MN/m] | mean F_c [MN/m] | Evans [MN/m] | Nishimatsu phi formula [MN/m] | Nishimatsu phi 16 [MN/m] |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        f = lambda k: float(r[k]) / 1e6 if r.get(k) else float("nan")
        print(f"| {r[key]} | {f('peak_cutting_force'):.3f} | {f('mean_cutting_force'):.3f} | {f('evans_force'):.3f} | "
              f"{f('nishimatsu_force'):.3f} | {f('nishimatsu_force_phi16'):.3f} |")
PY
fi
