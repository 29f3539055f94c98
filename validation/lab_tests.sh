#!/usr/bin/env bash
# validation/lab_tests.sh: the laboratory-test study of docs/lab_tests.md (issue 4, paper section 6).
#
# Runs the built-in lab tests (paper-compression, paper-tension, paper-brazilian) with the paper's
# micro-parameters and one variation at a time, reads the figures from each run's summary.json and prints
# markdown tables. It measures; it does not tune anything.
#
#   validation/lab_tests.sh [GROUP ...]     groups: count seed stiffness strength gap rate heterogeneity (default: all)
#
# Environment: BUILD (default build-f; or ROCKDEM=<program> to use that one, unbuilt), OUT (default /tmp/rockdem-lab-tests), THREADS (default 1).
# A run whose summary.json already exists in OUT is not run again (delete OUT to start afresh).
# Wall time on one core: about 10 minutes for all groups (compression ~15-25 s, Brazilian ~20 s, tension ~3 s).
set -euo pipefail

ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${BUILD:-$ROOT/build-f}
OUT=${OUT:-/tmp/rockdem-lab-tests}
THREADS=${THREADS:-1}
GROUPS_WANTED=("$@")
[ ${#GROUPS_WANTED[@]} -eq 0 ] && GROUPS_WANTED=(count seed stiffness strength gap rate heterogeneity)

if [ -n "${ROCKDEM:-}" ]; then
    :  # a given program (e.g. a copy that later builds do not touch)
else
    if [ ! -f "$BUILD/build.ninja" ] && [ ! -f "$BUILD/Makefile" ]; then
        cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
    fi
    cmake --build "$BUILD" --target rockdem >/dev/null
    ROCKDEM="$BUILD/rockdem"
fi
mkdir -p "$OUT/files"

want() { local g; for g in "${GROUPS_WANTED[@]}"; do [ "$g" = "$1" ] && return 0; done; return 1; }

# run_test CASE TEST SED_EXPR [--set key=value ...]
#   TEST: compression | tension | brazilian (the built-in paper-TEST); SED_EXPR edits the scenario text
#   (the [[interactions]] block cannot be set with --set); "" for none.
run_test() {
    local case=$1 test=$2 edit=$3
    shift 3
    local dir="$OUT/$case/$test"
    [ -f "$dir/summary.json" ] && return 0
    local file="$OUT/files/$case-$test.toml"
    if [ -n "$edit" ]; then "$ROCKDEM" show "paper-$test" | sed -e "$edit" >"$file"; else "$ROCKDEM" show "paper-$test" >"$file"; fi
    echo "running $case/$test $*" >&2
    "$ROCKDEM" run "$file" --threads "$THREADS" --quiet --out "$dir" "$@" >"$OUT/files/$case-$test.log" 2>&1 ||
        echo "  $case/$test failed (see $OUT/files/$case-$test.log)" >&2
}

# The Brazilian disc is generated at the solid fraction of the square specimen of the same case.
fraction_of() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['specimen']['solid_fraction'])" "$OUT/$1/compression/summary.json"; }

# run_case CASE TESTS SED_EXPR [--set ...]: TESTS is a list like "compression tension brazilian".
run_case() {
    local case=$1 tests=$2 edit=$3
    shift 3
    local t
    for t in $tests; do
        if [ "$t" = brazilian ]; then
            # the square specimen's keys (count) do not apply to the disc; keep the seed and the edits
            local sets=() a
            for a in "$@"; do case "$a" in specimen.count=*) ;; *) sets+=("$a") ;; esac; done
            local s2=()
            for a in "${sets[@]}"; do [ "$a" != --set ] && s2+=(--set "$a"); done
            run_test "$case" brazilian "$edit" "${s2[@]}" --set "specimen.solid_fraction=$(fraction_of "$case")"
        else
            run_test "$case" "$t" "$edit" "$@"
        fi
    done
}

STIFF='s/^normal_stiffness = 2e10/normal_stiffness = 1e10/; s/^shear_stiffness = 2e10/shear_stiffness = 1e10/'
SWAP='s/^bond_tensile_strength = 1e5/bond_tensile_strength = 1e6/; s/^bond_shear_strength = 1e6/bond_shear_strength = 1e5/'

if want count; then
    for n in 1950 2000 2050 2100; do run_case "count-$n" "compression tension brazilian" "" --set specimen.count=$n; done
fi
if want seed; then
    run_case count-2100 "compression tension brazilian" "" --set specimen.count=2100
    for s in 2 3; do run_case "seed-$s" "compression tension brazilian" "" --set specimen.seed=$s; done
fi
if want stiffness; then run_case stiffness-1e10 "compression tension" "$STIFF"; fi
if want strength; then run_case strength-swapped "compression tension" "$SWAP"; fi
if want gap; then
    for g in 0 5e-5; do run_case "gap-$g" "compression tension" "" --set specimen.gap_tolerance=$g; done
fi
if want rate; then
    for v in 0.025 0.1; do run_case "speed-$v" "compression tension" "" --set scenario.loading_speed=$v; done
fi
if want heterogeneity; then
    run_case count-2100 "compression tension" "" --set specimen.count=2100
    for m in 10 3; do
        run_case "weibull-$m" "compression tension" "" --set 'bonding.strength_distribution="weibull"' \
            --set bonding.weibull_modulus=$m
    done
fi

python3 - "$OUT" "${GROUPS_WANTED[@]}" <<'EOF'
import json, os, statistics, sys

out, groups = sys.argv[1], sys.argv[2:]

def load(case, test):
    p = os.path.join(out, case, test, "summary.json")
    if not os.path.exists(p):
        return None
    return json.load(open(p))

def row(case):
    c, t, b = load(case, "compression"), load(case, "tension"), load(case, "brazilian")
    r = {}
    if c:
        cr = c["results"]
        r.update(phi=c["specimen"]["solid_fraction"], Z=c["specimen"]["coordination_number"], E=cr["youngs_modulus"] / 1e9,
                 nu=cr["poisson_ratio"], sc=cr["peak_stress"] / 1e6, ep=cr["strain_at_peak"], qs=cr.get("platen_force_mismatch_at_half_peak"),
                 sec=c["wall_seconds"], bonds=cr["bonds_initial"], N=cr["particles"])
    if t:
        r.update(st=t["results"]["tensile_strength"] / 1e6, Et=t["results"]["youngs_modulus"] / 1e9)
        r["sec"] = r.get("sec", 0) + t["wall_seconds"]
        r.setdefault("phi", t["specimen"]["solid_fraction"]); r.setdefault("Z", t["specimen"]["coordination_number"])
    if b:
        r.update(sb=b["results"]["tensile_strength"] / 1e6)
        r["sec"] = r.get("sec", 0) + b["wall_seconds"]
    return r

def f(v, fmt):
    return "" if v is None else format(v, fmt)

head = "| case | N | solid fraction | Z (bonds/disc) | E [GPa] | nu | sigma_c [MPa] | strain at peak | sigma_t direct [MPa] | E tension [GPa] | sigma_t Brazilian [MPa] | platen mismatch | wall s |"
sep = "|" + "---|" * (head.count("|") - 1)

def table(title, cases):
    rows = [(name, row(case)) for name, case in cases]
    rows = [(n, r) for n, r in rows if r]
    if not rows:
        return []
    print(f"\n### {title}\n\n{head}\n{sep}")
    for n, r in rows:
        print(f"| {n} | {r.get('N', '')} | {f(r.get('phi'), '.3f')} | {f(r.get('Z'), '.2f')} | {f(r.get('E'), '.2f')} | {f(r.get('nu'), '.3f')} | "
              f"{f(r.get('sc'), '.1f')} | {f(r.get('ep'), '.2e')} | {f(r.get('st'), '.2f')} | {f(r.get('Et'), '.2f')} | {f(r.get('sb'), '.2f')} | "
              f"{f(r.get('qs'), '.1e')} | {f(r.get('sec'), '.0f')} |")
    return rows

print("Paper (section 6): E = 14 GPa, sigma_c = 60 MPa, sigma_t (direct tension) = 12.7 MPa; the rock: 10 MPa.")
if "count" in groups:
    table("Specimen count (109 x 109 mm, seed 1, paper parameters)", [(f"{n} discs", f"count-{n}") for n in (1950, 2000, 2050, 2100)])
if "seed" in groups:
    rows = table("Seeds, 2100 discs", [("seed 1", "count-2100"), ("seed 2", "seed-2"), ("seed 3", "seed-3")])
    if len(rows) >= 2:
        print()
        for key, name in (("phi", "solid fraction"), ("Z", "Z"), ("E", "E [GPa]"), ("nu", "nu"), ("sc", "sigma_c [MPa]"), ("ep", "strain at peak"),
                          ("st", "sigma_t direct [MPa]"), ("sb", "sigma_t Brazilian [MPa]")):
            v = [r[key] for _, r in rows if key in r]
            if len(v) >= 2:
                m, s = statistics.mean(v), statistics.stdev(v)
                print(f"- {name}: mean {m:.4g}, standard deviation {s:.2g} ({100 * s / m:.1f}%), range {min(v):.4g}-{max(v):.4g} over {len(v)} seeds")
if "stiffness" in groups:
    table("Stiffness convention (2100 discs, seed 1)", [("k_n = k_t = 20 GPa per contact (kept)", "count-2100"),
                                                        ("k = 20 GPa per particle, two in series: 10 GPa per contact", "stiffness-1e10")])
if "strength" in groups:
    table("Strength reading (2100 discs, seed 1)", [("R_n = 0.1 MN/m, R_t = 1 MN/m (as printed)", "count-2100"),
                                                    ("R_n = 1 MN/m, R_t = 0.1 MN/m (swapped)", "strength-swapped")])
if "gap" in groups:
    table("Bonding gap tolerance (2100 discs, seed 1)", [("gap 0", "gap-0"), ("gap 1e-5 m (default, 0.01 r_min)", "count-2100"), ("gap 5e-5 m", "gap-5e-5")])
if "heterogeneity" in groups:
    table("Bond strength heterogeneity: Weibull factor on R_n and R_t, mean 1 (2100 discs, seed 1)",
          [("uniform (paper)", "count-2100"), ("Weibull m = 10 (cv 0.12)", "weibull-10"), ("Weibull m = 3 (cv 0.36)", "weibull-3")])
if "rate" in groups:
    rows = table("Loading speed of each platen (2100 discs, seed 1)", [("0.025 m/s", "speed-0.025"), ("0.05 m/s (default)", "count-2100"), ("0.1 m/s", "speed-0.1")])
    d = {n: r for n, r in rows}
    base = d.get("0.05 m/s (default)")
    if base:
        print()
        for n in ("0.025 m/s", "0.1 m/s"):
            if n in d and "sc" in d[n]:
                print(f"- {n} against 0.05 m/s: sigma_c changes by {100 * (d[n]['sc'] / base['sc'] - 1):+.2f}%, "
                      f"E by {100 * (d[n]['E'] / base['E'] - 1):+.2f}%, sigma_t by {100 * (d[n].get('st', float('nan')) / base.get('st', float('nan')) - 1):+.2f}%")
EOF
