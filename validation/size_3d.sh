#!/usr/bin/env bash
# Issue 7 size check: a 3D wedge cut of a block of about 200,000 spheres (validation/cutting_3d_200k.toml)
# run to the end; prints its time, peak memory and particle-steps per second.
#   bash validation/size_3d.sh        (ROCKDEM_BIN=<program>, THREADS=<n>, default 1)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${ROCKDEM_BIN:-./build/rockdem}
[ -x "$bin" ] || bash scripts/build.sh
out=runs/validation-size-3d
mkdir -p "$out"
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive} /usr/bin/time -f "%e s wall, %U s user, %M kB peak memory" -o "$out/time.txt" \
    "$bin" run validation/cutting_3d_200k.toml --quiet --threads "${THREADS:-1}" --out "$out/run"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
cat "$out/time.txt"
python3 - "$out/run/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); r = s["results"]; sp = s["specimen"]
print(f"status {s['status']}: {s['particles']} spheres ({sp['bonds']} bonds, generated in {sp['generation_seconds']:.0f} s), "
      f"{s['steps']} steps, stepping {s['wall_seconds']:.0f} s, {s['particle_steps_per_second']:.3g} particle-steps/s; "
      f"peak F_c {r['peak_cutting_force']:.4g} N, mean F_c {r['mean_cutting_force']:.4g} N, bonds broken {r['bonds_broken']}")
PY
