#!/usr/bin/env bash
# Issue 4: how long the generator takes for 100,000 discs and 100,000 spheres (radii 1-1.5 mm, seeded
# staged radius growth with FIRE relaxation, then bonding), and the packing it gives. One step is run so
# that the specimen is bonded and written. Results: runs/validation-specimens/<case>/summary.json.
#   bash validation/specimens.sh            (ROCKDEM_BIN=<program> to use another build)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${ROCKDEM_BIN:-./build/rockdem}
[ -x "$bin" ] || bash scripts/build.sh
out=runs/validation-specimens
mkdir -p "$out"
for case in gen_100k_discs gen_100k_spheres; do
  /usr/bin/time -f "%e s wall, %M kB peak memory" -o "$out/$case.time" \
      "$bin" run "validation/specimens/$case.toml" --quiet --threads 1 --out "$out/$case"
done
echo "| specimen | particles | solid fraction | bonds per particle | max overlap / r | generation s | run wall, peak memory |"
echo "|---|---|---|---|---|---|---|"
for case in gen_100k_discs gen_100k_spheres; do
  python3 - "$out/$case/summary.json" "$case" "$(cat "$out/$case.time")" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))["specimen"]
print(f"| {sys.argv[2]} | {s['count']} | {s['solid_fraction']:.3f} | {s['coordination_number']:.2f} | "
      f"{s['max_overlap_over_radius']:.1e} | {s['generation_seconds']:.0f} | {sys.argv[3]} |")
PY
done
