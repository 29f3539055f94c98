#!/usr/bin/env bash
# Validation of 3D cutting with meshed tools (issue 7):
#  (a) wedge: the built-in cutting-3d-wedge (a wedge as wide as a 60 x 15 x 40 mm slab of spheres, between
#      frictionless side walls; rake 30 deg, depth 12 mm) against the 2D case of the same depth, rake and
#      slab section (60 x 40 mm of discs), each rock calibrated to the paper's sandstone by `rockdem calibrate`
#      (docs/calibration.md, the direct-tension compromises); forces per unit width, their ratio 3D/2D and to
#      Evans (1) and Nishimatsu (2) with each rock's own measured sigma_t and sigma_c. Also the same 3D wedge
#      without side walls.
#  (b) pick: the built-in cutting-3d-pick at depths of cut 4, 8 and 12 mm: peak and mean forces.
# Small sizes: about 5-20 minutes on one core. Results: runs/validation-cutting-3d/.
#   bash validation/cutting_3d.sh [wedge|pick|all]
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-all}
bin=${ROCKDEM_BIN:-./build/rockdem}
[ -x "$bin" ] || bash scripts/build.sh
out=runs/validation-cutting-3d
mkdir -p "$out"
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
echo "machine load before: $(uptime)" | tee "$out/load.txt"

# The 2D counterpart of cutting-3d-wedge: the x-z section of the slab, discs of the same radii at the paper's
# density (2100 discs in 109 x 109 mm -> 424 in 60 x 40 mm), the 2D calibration of the paper's sandstone
# (docs/calibration.md, "2D direct (compromise)": sigma_c = 51.9 MPa, sigma_t = 11.38 MPa).
cat > "$out/cutting_2d_wedge.toml" <<'EOF'
[simulation]
dimension = 2
time_step = "auto"
output_interval = 50

[scenario]
type = "cutting"
rake_angle_deg = 30.0
clearance_angle_deg = 10.0
depth = 0.012
speed = 4.0
cut_length = 0.025
tool_normal_stiffness = 1.505e10
tool_shear_stiffness = 1.505e10
tool_friction = 0.3
rock_tensile_strength = 11.38e6
rock_compressive_strength = 51.9e6

[specimen]
material = "rock"
size = [0.06, 0.04]
radius_min = 0.001
radius_max = 0.0015
count = 424
seed = 1

[[materials]]
name = "rock"
density = 2650.0
translational_damping = 0.2
rotational_damping = 0.2

[[interactions]]
materials = ["rock", "rock"]
normal_stiffness = 1.505e10
shear_stiffness = 1.505e10
friction_coefficient = 0.839
bond_tensile_strength = 4.167e4
bond_shear_strength = 7.167e5
EOF

if [ "$what" = wedge ] || [ "$what" = all ]; then
  "$bin" run "$out/cutting_2d_wedge.toml" --quiet --out "$out/wedge-2d"
  "$bin" run cutting-3d-wedge --quiet --out "$out/wedge-3d"
  "$bin" run cutting-3d-wedge --quiet --out "$out/wedge-3d-no-walls" --set scenario.side_walls=none
  python3 - "$out" <<'PY' | tee "$out/wedge.md"
import json, sys
out = sys.argv[1]
def load(name):
    s = json.load(open(f"{out}/{name}/summary.json"))
    return s, s["results"]
rows = []
s2, r2 = load("wedge-2d")
rows.append(("2D, per metre", r2["peak_cutting_force"], r2["mean_cutting_force"], r2["mean_normal_force"], 0.0,
             r2["evans_force"], r2["nishimatsu_force"], r2["nishimatsu_force_phi16"], r2["particles"], s2))
for name, label in (("wedge-3d", "3D, frictionless side walls"), ("wedge-3d-no-walls", "3D, no side walls")):
    s, r = load(name)
    rows.append((label, r["peak_cutting_force_per_width"], r["mean_cutting_force_per_width"],
                 r["mean_normal_force_per_width"], r["mean_side_force_per_width"], r["evans_force_per_width"],
                 r["nishimatsu_force_per_width"], r["nishimatsu_force_phi16_per_width"], r["particles"], s))
print("| case | particles | peak F_c/w [kN/m] | mean F_c/w [kN/m] | mean F_n/w [kN/m] | mean F_s/w [kN/m] | Evans [kN/m] | "
      "Nishimatsu phi formula / 16 deg [kN/m] | mean/Evans | peak/Evans | mean/Nishimatsu (formula) | wall s | particle-steps/s |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for label, peak, mean, normal, side, ev, ni, ni16, n, s in rows:
    print(f"| {label} | {n} | {peak/1e3:.1f} | {mean/1e3:.1f} | {normal/1e3:.1f} | {side/1e3:.2f} | {ev/1e3:.1f} | "
          f"{ni/1e3:.1f} / {ni16/1e3:.1f} | {mean/ev:.2f} | {peak/ev:.2f} | {mean/ni:.2f} | {s['wall_seconds']:.0f} | "
          f"{s['particle_steps_per_second']:.3g} |")
base = rows[0]
for row in rows[1:]:
    print(f"\n{row[0]} / 2D: peak {row[1]/base[1]:.2f}, mean {row[2]/base[2]:.2f}; "
          f"(mean/Evans) 3D / 2D {(row[2]/row[5])/(base[2]/base[5]):.2f}")
PY
fi

if [ "$what" = pick ] || [ "$what" = all ]; then
  dirs=()
  for depth in 0.004 0.008 0.012; do
    "$bin" run cutting-3d-pick --quiet --out "$out/pick-d$depth" --set scenario.depth=$depth
    dirs+=("$out/pick-d$depth")
  done
  python3 - "${dirs[@]}" <<'PY' | tee "$out/pick.md"
import json, sys
print("| depth [mm] | particles | peak F_c [kN] | mean F_c [kN] | peak F_n [kN] | mean F_n [kN] | peak F_s [kN] | mean F_s [kN] | "
      "bonds broken | chips | specific energy [MJ/m^3] | wall s |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
for d in sys.argv[1:]:
    s = json.load(open(d + "/summary.json")); r = s["results"]
    print(f"| {r['depth']*1e3:.0f} | {r['particles']} | {r['peak_cutting_force']/1e3:.2f} | {r['mean_cutting_force']/1e3:.2f} | "
          f"{r['peak_normal_force']/1e3:.2f} | {r['mean_normal_force']/1e3:.2f} | {r['peak_side_force']/1e3:.2f} | "
          f"{r['mean_side_force']/1e3:.3f} | {r['bonds_broken']} | {len(r['chips'])} | {r['specific_energy']/1e6:.1f} | "
          f"{s['wall_seconds']:.0f} |")
PY
fi
echo "machine load after: $(uptime)" | tee -a "$out/load.txt"
