#!/usr/bin/env python3
"""Loading explicit bonds ([bonding] pairs / pairs_file): wall time and peak memory of a run cut to one step.
See docs/performance.md ("Loading explicit bonds").

  python3 bench/bond_loading.py lattice BIN [--edge 100]
      1M spheres (an edge^3 cubic lattice, r = 0.999 mm, 2 mm apart) from CSV with their 2.97M nearest-neighbour
      bonds in a pairs file; and the same specimen without bonds.
  python3 bench/bond_loading.py scaling BIN [--old OLD_BIN [--old-max 92000]] [--counts 23000,46000,92000,183968]
      The ~96k-disc specimen of bench/peers (A96k) with the first N of its ~184k bonds, inline (`pairs`,
      BIN and OLD_BIN) and as a file (`pairs_file`, BIN only); and without bonds.

Each run: `BIN run SCENARIO --threads 1 --quiet` under GNU time (elapsed and CPU s, max RSS); the whole
process, so the load time of the bonds is the difference from the same run without them. The specimen's own bonding
makes none (gap_tolerance = 0; the lattice's spheres are 2 um apart, A96k's discs shrunk by 5%), so every bond
is an explicit pair, as in a specimen imported with another code's bond list. The data is generated in build/bench_bonds (ROCKDEM_BONDS_WORK=DIR), never in git.
"""
import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE / "peers"))
import peers  # noqa: E402  (the A96k specimen: its cell, tiling and bond list)

SHRINK = 0.95  # A96k's radii in the imported file
WORK = Path(os.environ.get("ROCKDEM_BONDS_WORK", ROOT / "build" / "bench_bonds"))


def scenario(dim, csv, bonding, kn, bond_strength):
    return f"""[simulation]
dimension = {dim}
steps = 1
time_step = 1e-7
output_interval = 1000000000

[[materials]]
name = "rock"
density = 2500.0

[[interactions]]
materials = ["rock", "rock"]
normal_stiffness = {kn}
shear_stiffness = {kn}
friction_coefficient = 0.5
bond_tensile_strength = {bond_strength}
bond_shear_strength = {bond_strength}

[specimen]
material = "rock"
file = "{csv}"
gap_tolerance = 0
{bonding}"""


def write_pairs_file(path, pairs):
    with open(path, "w") as f:
        f.write("i,j\n")
        f.writelines(f"{i},{j}\n" for i, j in pairs)


def run(bin_path, toml, label):
    out = toml.with_suffix("")
    out = out.parent / (out.name + "_" + label + "_out")
    t = subprocess.run(["/usr/bin/time", "-f", "%e %U %S %M", bin_path, "run", str(toml), "--out", str(out), "--threads", "1",
                        "--quiet"], capture_output=True, text=True, env={**os.environ, "OMP_NUM_THREADS": "1"})
    if t.returncode != 0:
        raise SystemExit(f"{label} {toml.name}: exit {t.returncode}\n{t.stderr}")
    wall, user, system, rss_kib = t.stderr.strip().splitlines()[-1].split()
    s = json.loads((out / "summary.json").read_text())
    r = {"label": label, "scenario": toml.name, "wall_s": float(wall), "cpu_s": float(user) + float(system),
         "max_rss_mib": int(rss_kib) / 1024, "step_s": s["wall_seconds"], "particles": s["particles"],
         "bonds": s["bonds_initial"]}
    print(f"{label:>4} {toml.name:<28} wall {r['wall_s']:7.2f} s, CPU {r['cpu_s']:7.2f} s (the step {r['step_s']:.2f} s "
          f"wall)   max RSS {r['max_rss_mib']:6.0f} MiB   {r['particles']} particles, {r['bonds']} bonds", flush=True)
    return r


def cmd_lattice(args):
    d = WORK / "lattice"
    d.mkdir(parents=True, exist_ok=True)
    n, a, r = args.edge, 0.002, 0.000999
    csv = d / f"lattice{n}.csv"
    pairs_csv = d / f"lattice{n}_bonds.csv"
    if not pairs_csv.exists():
        t0 = time.time()
        with open(csv, "w") as f:
            f.write("x,y,z,radius\n")
            f.writelines(f"{a * x!r},{a * y!r},{a * z!r},{r!r}\n" for z in range(n) for y in range(n) for x in range(n))
        idx = lambda x, y, z: x + n * (y + n * z)  # noqa: E731
        pairs = []
        for z in range(n):
            for y in range(n):
                for x in range(n):
                    p = idx(x, y, z)
                    if x + 1 < n: pairs.append((p, p + 1))
                    if y + 1 < n: pairs.append((p, p + n))
                    if z + 1 < n: pairs.append((p, p + n * n))
        write_pairs_file(pairs_csv, pairs)
        print(f"== wrote {n ** 3} spheres and {len(pairs)} pairs in {time.time() - t0:.1f} s ({d})", flush=True)
    plain = d / "lattice_no_bonds.toml"
    plain.write_text(scenario(3, csv.name, "", 5e7, 2.5e3))
    bonded = d / "lattice_pairs_file.toml"
    bonded.write_text(scenario(3, csv.name, f'\n[bonding]\npairs_file = "{pairs_csv.name}"\n', 5e7, 2.5e3))
    results = [run(args.bin, plain, "new"), run(args.bin, bonded, "new")]
    (d / "results.json").write_text(json.dumps(results, indent=1))


def cmd_scaling(args):
    d = WORK / "a96k"
    d.mkdir(parents=True, exist_ok=True)
    csv, all_pairs = d / "A96k.csv", d / "A96k_bonds.csv"
    if not all_pairs.exists():
        t0 = time.time()
        (d / "cell2d.toml").write_text(peers.CELL_TOML["cell2d"])
        subprocess.run([args.bin, "run", str(d / "cell2d.toml"), "--out", str(d / "cell2d_run"), "--quiet", "--threads", "1"],
                       check=True)
        parts = peers.tile(peers.read_cell(d / "cell2d_run" / "specimen.csv", 2), 2, peers.CASES["A96k"][2])
        write_pairs_file(all_pairs, peers.find_bonds(parts, 2, peers.GAP_TOL))
        with open(csv, "w") as f:  # the discs shrunk by 5%: the specimen's own bonding (gap <= 0) makes none
            f.write("x,y,radius\n")
            f.writelines(",".join(repr(c) for c in x) + f",{SHRINK * r!r}\n" for x, r in parts)
        print(f"== A96k: {len(parts)} discs and their bonds in {time.time() - t0:.1f} s ({d})", flush=True)
    pairs = [tuple(map(int, line.split(","))) for line in all_pairs.read_text().splitlines()[1:]]
    kn, strength = peers.KN_2D, peers.BOND_2D
    plain = d / "a96k_no_bonds.toml"
    plain.write_text(scenario(2, csv.name, "", kn, strength))
    results = [run(args.bin, plain, "new")]
    for count in [int(c) for c in args.counts.split(",")]:
        some = pairs[:count]
        count = len(some)
        write_pairs_file(d / f"bonds_{count}.csv", some)
        inline = d / f"a96k_pairs_{count}.toml"
        inline.write_text(scenario(2, csv.name, "\n[bonding]\npairs = [" + ", ".join(f"[{i}, {j}]" for i, j in some) + "]\n",
                                   kn, strength))
        as_file = d / f"a96k_pairs_file_{count}.toml"
        as_file.write_text(scenario(2, csv.name, f'\n[bonding]\npairs_file = "bonds_{count}.csv"\n', kn, strength))
        results.append(run(args.bin, inline, "new") | {"pairs": count})
        results.append(run(args.bin, as_file, "new") | {"pairs": count})
        if args.old and count <= args.old_max:
            results.append(run(args.old, inline, "old") | {"pairs": count})
    (d / "results.json").write_text(json.dumps(results, indent=1))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    lat = sub.add_parser("lattice")
    lat.add_argument("bin")
    lat.add_argument("--edge", type=int, default=100)
    sc = sub.add_parser("scaling")
    sc.add_argument("bin")
    sc.add_argument("--old", help="a rockdem built before the one-merge bonding, to time it side by side")
    sc.add_argument("--counts", default="23000,46000,92000,183968")
    sc.add_argument("--old-max", type=int, default=92000,
                    help="time OLD_BIN up to this many pairs (it is quadratic: 184k pairs take minutes of CPU)")
    args = ap.parse_args()
    args.bin = str(Path(args.bin).resolve())
    if getattr(args, "old", None):
        args.old = str(Path(args.old).resolve())
    print(f"== {os.cpu_count()} cores, load {' '.join(Path('/proc/loadavg').read_text().split()[:3])}", flush=True)
    {"lattice": cmd_lattice, "scaling": cmd_scaling}[args.cmd](args)


if __name__ == "__main__":
    main()
