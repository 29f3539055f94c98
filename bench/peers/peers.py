#!/usr/bin/env python3
"""Side-by-side benchmark of rockdem and the peer DEM codes (ESyS-Particle, YADE, LAMMPS, LIGGGHTS).

Standard library only. Called by bench/peers/run_peers.sh; see docs/performance.md ("How to measure",
"Against the peers") and ../shared/PEERS.md for the set-up each peer gets.

  peers.py specimens WORK ROCKDEM        build the shared specimens once (rockdem packs the cells)
  peers.py run WORK ROCKDEM [--quick] [--cases A2k,B49k] [--codes rockdem,lammps] [--runs N] [--runs-1m N]
                             [--steps-scale X] [--threads 1,2] [--omp-wait-policy auto|passive|active|default]
  peers.py table WORK                    print the table again from WORK/results.json

Everything is in SI units except the ESyS-Particle input (mm-kg-s, 1 mm thick discs in 2D, as in
PEERS.md). Each code runs the same particles (the same bond list where it has breakable bonds), the
same time step, two platens moving inward at 0.1 m/s each, no gravity, no output while timed.
"""
import argparse
import csv
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
TEMPLATES = HERE / "templates"

DT = 1e-7                # s, every code, fixed
PLATEN_SPEED = 0.1       # m/s, each platen, inward
DENSITY = 2500.0         # kg/m^3
KN_2D = 20e9             # N/m per m of thickness (kn = ks)
KN_3D = 5e7              # N/m (kn = ks)
BOND_2D = 1e6            # N/m per m: bond strength, normal and shear
BOND_3D = 2.5e3          # N
FRICTION = 0.5
DAMPING = 0.1            # Cundall local (per-component) damping where the code has it
GAP_TOL = 1e-5           # m: bond every pair with a gap <= this (rockdem's default 0.01 r_min)
SKIN = 1e-4              # m: Verlet skin for the peers
WARMUP = 20              # peers: untimed steps before the timed ones (rockdem: its first step)

# The moment-carrying bond, like for like (rockdem-pbond: the parallel bond of Potyondy & Cundall 2004;
# esys-rotbond: ESyS's RotBond with its bending and torsion springs on). A bond of radius
# Rb = lambda min(r_i, r_j), lambda = 1; ESyS takes one set of spring constants for every bond, so it gets
# those of Rb = 7/6 mm, the mean of min(r_i, r_j) for radii uniform in [1, 1.5] mm. rockdem's patch and its
# linear contact springs share the common case's kn (k_b A = kn/2 at that radius, contact springs kn/2: a bonded
# pair as stiff as the brittle bond; with the patch alone at kn, B49k's critical step, 9.07e-8 s, falls below
# the common 1e-7 s); ESyS's RotBond is the whole bond (normal and shear springs kn). The bending and twisting
# springs are k_b I and k_b J; the strengths are the common case's bond strength over A (tension and cohesion; friction angle 0)
# and the moments that reach them alone (beta = 1): M_b = strength I / (A Rb), M_t = strength J / (A Rb).
# 2D per m of thickness: A = 2 Rb, I = 2/3 Rb^3; 3D: A = pi Rb^2, I = pi Rb^4 / 4; J = 2 I (in 2D nothing
# twists: J only gives ESyS's torsion spring a value).
BOND_RADIUS = 7.0 / 6.0 * 1e-3   # m


def bond_section(dim, rb=BOND_RADIUS):
    """(A, I, J) of a bond of radius rb: 2D per m of thickness (m, m^3, m^3), 3D (m^2, m^4, m^4)."""
    area, inertia = (2.0 * rb, 2.0 / 3.0 * rb ** 3) if dim == 2 else (math.pi * rb ** 2, math.pi * rb ** 4 / 4.0)
    return area, inertia, 2.0 * inertia


# name: (dimension, cell, tiles, steps, quick steps, codes that can run it)
CASES = {
    "A2k":  (2, "cell2d", (1, 1), 10000, 1000, ["rockdem", "rockdem-pbond", "esys", "esys-rotbond", "lammps"]),
    "A96k": (2, "cell2d", (7, 7), 500, 50, ["rockdem", "rockdem-pbond", "esys", "esys-rotbond", "lammps"]),
    "B49k": (3, "cell3d", (2, 2, 2), 500, 50,
             ["rockdem", "rockdem-pbond", "esys", "esys-rotbond", "yade", "lammps", "liggghts"]),
    "M1":   (3, "cell3d", (6, 6, 5), 1000, 20, ["rockdem"]),
}
# What a peer runs instead of a case it cannot run (no 2D: the nearest is the 3D case).
NEAREST = {"yade": {"A2k": "B49k", "A96k": "B49k"}, "liggghts": {"A2k": "B49k", "A96k": "B49k"}}
CODES = ["rockdem", "esys", "yade", "lammps", "liggghts"]
MOMENT_CODES = ["rockdem-pbond", "esys-rotbond"]   # run only when named in --codes
ALL_CODES_NOTE = {
    "esys": "bonded: RotBond (kn=ks, break by force) + RotFriction + local damping 0.1 + 2 moving planar walls",
    "esys-rotbond": "bonded: RotBond with bending and torsion springs (kn=ks, kb, kt; break by force and moment) "
                    "+ RotFriction + local damping 0.1 + 2 moving planar walls",
    "rockdem-pbond": "bonded: parallel bond (PC2004; k_b A = kn/2, bending and twist) + linear contact springs kn/2 + "
                     "friction + damping 0.1 + 2 moving planes",
    "yade": "bonded: CohFrictMat fragile (kn=ks, no moments) + NewtonIntegrator damping 0.1 + 2 moving boxes",
    "lammps": "UNBONDED gran/hooke/history (no BPM in the Debian build) + wall/gran/region moving planes",
    "liggghts": "UNBONDED gran hooke/stiffness + tangential history (no bonds in PUBLIC) + 2 moving STL meshes",
    "rockdem": "bonded: Eq. 13-14 bonds (kn=ks, break by force) + friction + damping 0.1 + 2 moving planes",
}

# OpenMP codes (rockdem, YADE): on a machine shared with other work (load above the core count) threads
# waiting at a barrier must sleep ("passive"): spinning ones steal the core from the thread being waited
# for (rockdem's 2-thread A2k ran 20x slower with spinning there). On an idle machine sleeping costs a
# futex wake-up per parallel region, so the default spin policy is faster. --omp-wait-policy auto (the
# default) picks passive only when the 1-minute load average at the start is at least the core count.
OMP_ENV = {}
# --realtime: every timed run (rockdem and the peers alike) under `chrt --fifo 1`, the lowest real-time priority
# (root), so that a machine loaded by other work times the codes as an idle one would. ESyS-Particle's master
# and worker exchange messages every step, and each exchange with a descheduled partner waits for a time slice:
# at a load average of 9 on the 2-core machine its A2k ran 26-90x slower (nice -n -10: the same), rockdem's
# 1.8x; under chrt both ran as on the idle machine (ESyS A2k 2.59e6 particle-steps/s, PEERS.md's idle 2.61e6).
# The kernel's real-time throttling (sched_rt_runtime_us) leaves 5% of each second to everything else.
RUN_PREFIX = []
ENV_MPI = {"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
           "OMPI_MCA_rmaps_base_oversubscribe": "1", "OMPI_MCA_btl_vader_single_copy_mechanism": "none"}


def log(msg):
    print(msg, flush=True)


def loadavg():
    return " ".join(Path("/proc/loadavg").read_text().split()[:3])


# ---------------------------------------------------------------------------------------------------
# Specimens
# ---------------------------------------------------------------------------------------------------
def cell_toml(dim, stiffness, edge, solid_fraction):
    """rockdem's scenario that packs one cell: radii 1-1.5 mm, seed 6, bonded at gaps <= 1e-5 m."""
    return f"""[simulation]
dimension = {dim}
steps = 0
time_step = 1e-7
[[materials]]
name = "rock"
density = 2500.0
[[interactions]]
materials = ["rock", "rock"]
normal_stiffness = {stiffness}
[specimen]
material = "rock"
size = [{", ".join([edge] * dim)}]
radius_min = 0.001
radius_max = 0.0015
solid_fraction = {solid_fraction}
seed = 6
gap_tolerance = 1e-5
"""


CELL_TOML = {
    # 2D: ~2,000 discs, radii 1-1.5 mm, in 109 x 109 mm (solid fraction 0.83, as PEERS.md's A2k).
    "cell2d": cell_toml(2, "2e10", "0.109", "0.83"),
    # 3D: a 43.65 mm cube of ~6,100 spheres (solid fraction 0.62), tiled 2x2x2 for ~49k spheres.
    "cell3d": cell_toml(3, "5e7", "0.04365", "0.62"),
}


def read_cell(path, dim):
    rows = []
    with open(path) as f:
        r = csv.DictReader(f)
        for row in r:
            x = [float(row[k]) for k in ("x", "y", "z")[:dim]]
            rows.append((x, float(row["radius"])))
    return rows


def tile(cell, dim, tiles):
    """Repeat the cell's box (its particles' bounding box) tiles[k] times along each axis."""
    lo = [min(p[0][k] - p[1] for p in cell) for k in range(dim)]
    hi = [max(p[0][k] + p[1] for p in cell) for k in range(dim)]
    edge = [hi[k] - lo[k] for k in range(dim)]
    out = []
    ranges = [range(t) for t in tiles]
    import itertools
    for idx in itertools.product(*ranges):
        for x, r in cell:
            out.append(([x[k] - lo[k] + idx[k] * edge[k] for k in range(dim)], r))
    return out


def find_bonds(parts, dim, tol):
    """Every pair with gap <= tol (the rule of rockdem's bond_touching_pairs), i < j, sorted."""
    rmax = max(r for _, r in parts)
    h = 2 * rmax + tol
    grid = {}
    for i, (x, _) in enumerate(parts):
        key = tuple(int(math.floor(c / h)) for c in x)
        grid.setdefault(key, []).append(i)
    import itertools
    offsets = list(itertools.product((-1, 0, 1), repeat=dim))
    bonds = []
    for key, members in grid.items():
        for off in offsets:
            other = grid.get(tuple(key[k] + off[k] for k in range(dim)))
            if not other:
                continue
            for i in members:
                xi, ri = parts[i]
                for j in other:
                    if j <= i:
                        continue
                    xj, rj = parts[j]
                    d = math.sqrt(sum((xi[k] - xj[k]) ** 2 for k in range(dim)))
                    if d - ri - rj <= tol:
                        bonds.append((i, j))
    bonds.sort()
    return bonds


def write_case(work, name, parts, bonds, dim):
    d = work / "specimens"
    with open(d / f"{name}.csv", "w") as f:
        f.write("x,y,radius\n" if dim == 2 else "x,y,z,radius\n")
        for x, r in parts:
            f.write(",".join(repr(c) for c in x) + f",{r!r}\n")
    if bonds is not None:
        with open(d / f"{name}_bonds.txt", "w") as f:
            for i, j in bonds:
                f.write(f"{i} {j}\n")
    lo = [min(p[0][k] - p[1] for p in parts) for k in range(dim)]
    hi = [max(p[0][k] + p[1] for p in parts) for k in range(dim)]
    solid = sum(math.pi * r * r if dim == 2 else 4 / 3 * math.pi * r ** 3 for _, r in parts)
    vol = math.prod(hi[k] - lo[k] for k in range(dim))
    meta = {"name": name, "dimension": dim, "N": len(parts), "bonds": len(bonds) if bonds is not None else None,
            "lo": lo, "hi": hi, "solid_fraction": solid / vol,
            "bonds_per_particle": 2 * len(bonds) / len(parts) if bonds is not None else None}
    (d / f"{name}.json").write_text(json.dumps(meta, indent=1))
    return meta


def cmd_specimens(work, rockdem):
    d = work / "specimens"
    d.mkdir(parents=True, exist_ok=True)
    if (d / "done").exists():
        log(f"== specimens already built in {d}")
        return
    for cell, text in CELL_TOML.items():
        (d / f"{cell}.toml").write_text(text)
        out = d / f"{cell}_run"
        t0 = time.time()
        subprocess.run([rockdem, "run", str(d / f"{cell}.toml"), "--out", str(out), "--quiet", "--threads", "1"],
                       check=True)
        shutil.copy(out / "specimen.csv", d / f"{cell}.csv")
        s = json.loads((out / "summary.json").read_text())
        log(f"== rockdem packed {cell}: {s['particles']} particles, {s['specimen'].get('bonds')} bonds, "
            f"solid fraction {s['specimen'].get('solid_fraction')}, {time.time() - t0:.1f} s")
    for name, (dim, cell, tiles, *_rest) in CASES.items():
        t0 = time.time()
        parts = tile(read_cell(d / f"{cell}.csv", dim), dim, tiles)
        bonds = find_bonds(parts, dim, GAP_TOL) if name != "M1" else None  # M1: rockdem bonds it itself
        meta = write_case(work, name, parts, bonds, dim)
        log(f"== specimen {name}: N = {meta['N']}, bonds = {meta['bonds']}, solid fraction "
            f"{meta['solid_fraction']:.3f}, box {[round(h - l, 5) for l, h in zip(meta['lo'], meta['hi'])]} m "
            f"({time.time() - t0:.1f} s)")
    (d / "done").write_text("ok\n")


# ---------------------------------------------------------------------------------------------------
# Inputs per code (written from the shared lists; templates in bench/peers/templates)
# ---------------------------------------------------------------------------------------------------
def template(name, **values):
    text = (TEMPLATES / name).read_text()
    for k, v in values.items():
        text = text.replace("@" + k + "@", str(v))
    left = re.findall(r"@[A-Z0-9_]+@", text)
    if left:
        raise SystemExit(f"template {name}: unfilled {left}")
    return text


def load_case(work, name):
    d = work / "specimens"
    meta = json.loads((d / f"{name}.json").read_text())
    return meta


def rock_bond_keys(dim, parallel_bond):
    """The rock pair's bond keys: the paper's bond (Eq. 13-14: strengths in N, 2D N/m), or the parallel bond
    above (model = "parallel_bond", in parallel with the linear contact springs, kn/2 each)."""
    kn = KN_2D if dim == 2 else KN_3D
    bond = BOND_2D if dim == 2 else BOND_3D
    if not parallel_bond:
        return f"bond_tensile_strength = {bond!r}\nbond_shear_strength = {bond!r}"
    area, _, _ = bond_section(dim)
    return "\n".join([
        'model = "parallel_bond"',
        "radius_multiplier = 1.0",
        f"bond_normal_stiffness = {kn / (2 * area)!r}      # Pa/m: k_b A = kn/2 at Rb = 7/6 mm",
        f"bond_shear_stiffness = {kn / (2 * area)!r}",
        f"bond_tensile_strength = {bond / area!r}      # Pa: the common bond strength over A",
        f"bond_cohesion = {bond / area!r}",
        "bond_friction_angle = 0.0",
        "moment_contribution = 1.0"])


def rockdem_input(work, name, meta, steps, parallel_bond=False):
    dim = meta["dimension"]
    lo, hi = meta["lo"], meta["hi"]
    ax = dim - 1  # platens along y (2D) / z (3D)
    zero = [0.0] * dim

    def vec(v):
        return "[" + ", ".join(repr(float(c)) for c in v) + "]"

    plo, phi, nlo, nhi, vlo, vhi = list(zero), list(zero), list(zero), list(zero), list(zero), list(zero)
    plo[ax], phi[ax] = lo[ax], hi[ax]
    nlo[ax], nhi[ax] = 1.0, -1.0
    vlo[ax], vhi[ax] = PLATEN_SPEED, -PLATEN_SPEED
    kn = KN_2D if dim == 2 else KN_3D
    contact_kn = kn / 2 if parallel_bond else kn  # the parallel bond's contact springs: kn/2 beside the patch's
    text = template("rockdem.toml", DIM=dim, STEPS=steps, DT=DT, DENSITY=DENSITY, DAMPING=DAMPING, KN=kn, ROCK_KN=contact_kn,
                    FRICTION=FRICTION, BOND_KEYS=rock_bond_keys(dim, parallel_bond), CSV=f"{name}.csv", GAP=GAP_TOL,
                    PLO=vec(plo), PHI=vec(phi), NLO=vec(nlo), NHI=vec(nhi), VLO=vec(vlo), VHI=vec(vhi))
    p = work / "specimens" / f"{name}_rockdem{'_pbond' if parallel_bond else ''}.toml"
    p.write_text(text)
    return p


def read_parts(work, name, dim):
    return read_cell(work / "specimens" / f"{name}.csv", dim)


def read_bonds(work, name):
    with open(work / "specimens" / f"{name}_bonds.txt") as f:
        return [tuple(map(int, line.split())) for line in f if line.strip()]


def esys_input(work, name, meta, steps, workers, moments=False):
    """ESyS geo file in mm (particles + bonds, tag 0) and the driver script; moments: RotBond's bending and
    torsion springs on (esys-rotbond), else off (esys)."""
    dim = meta["dimension"]
    d = work / "esys"
    d.mkdir(exist_ok=True)
    geo = d / f"{name}.geo"
    if not geo.exists():
        parts = read_parts(work, name, dim)
        bonds = read_bonds(work, name)
        lo = [c * 1e3 for c in meta["lo"]] + ([-1.5] if dim == 2 else [])
        hi = [c * 1e3 for c in meta["hi"]] + ([1.5] if dim == 2 else [])
        with open(geo, "w") as f:
            f.write("LSMGeometry 1.2\n")
            f.write("BoundingBox " + " ".join(f"{c:.9g}" for c in lo + hi) + "\n")
            f.write("PeriodicBoundaries 0 0 0\n")
            f.write(f"Dimension {dim}D\n")
            f.write("BeginParticles\nSimple\n")
            f.write(f"{len(parts)}\n")
            for i, (x, r) in enumerate(parts):
                x3 = [c * 1e3 for c in x] + ([0.0] if dim == 2 else [])
                f.write(f"{x3[0]:.12g} {x3[1]:.12g} {x3[2]:.12g} {r * 1e3:.12g} {i} 0\n")
            f.write("EndParticles\nBeginConnect\n")
            f.write(f"{len(bonds)}\n")
            for i, j in bonds:
                f.write(f"{i} {j} 0\n")
            f.write("EndConnect\n")
    # mm-kg-s units: length 1e-3 m, force kg mm/s^2 = 1e-3 N; stiffness kg/s^2 = N/m.
    # 2D: 1 mm thick discs, so k = 20e9 N/m per m x 1 mm = 2e7 N/m and the bond strength 1e6 N/m x 1 mm = 1e3 N.
    if dim == 2:
        kn, brk = KN_2D * 1e-3, BOND_2D * 1e-3 * 1e3   # N/m; N -> kg mm/s^2
    else:
        kn, brk = KN_3D, BOND_3D * 1e3
    # Bending and torsion: none (springs 0, break moments out of reach), or the like-for-like bond above:
    # k_b I and k_b J (N m/rad, 2D x 1 mm), the break moments strength I/(A Rb), strength J/(A Rb) (N m);
    # N m -> kg mm^2/s^2 is x 1e6, and brk is already in kg mm/s^2 (x 1e3), so brk x I/(A Rb) in mm.
    kb, kt, brk_b, brk_t = 0.0, 0.0, 1e30, 1e30
    if moments:
        area, inertia, polar = bond_section(dim)
        thickness = 1e-3 if dim == 2 else 1.0
        k_bond = (KN_2D if dim == 2 else KN_3D) / (2 * area)      # Pa/m, as rockdem-pbond's
        kb, kt = k_bond * inertia * thickness * 1e6, k_bond * polar * thickness * 1e6
        brk_b, brk_t = brk * inertia / (area * BOND_RADIUS) * 1e3, brk * polar / (area * BOND_RADIUS) * 1e3
    ax = dim - 1
    margin = 5.0  # mm
    lo = [c * 1e3 - margin for c in meta["lo"]] + ([-margin] if dim == 2 else [])
    hi = [c * 1e3 + margin for c in meta["hi"]] + ([margin] if dim == 2 else [])
    stem = f"{name}_w{workers}{'_rotbond' if moments else ''}"
    script = template("esys_run.py", GEO=geo.name, COUNT=f"{stem}_bonds_left.dat", N=meta["N"], WORKERS=workers, DIM=dim, STEPS=steps,
                      WARMUP=WARMUP, DT=DT, KN=kn, BRK=brk, KB=kb, KT=kt, BRK_B=brk_b, BRK_T=brk_t,
                      MU=FRICTION, DAMPING=DAMPING,
                      DENSITY=DENSITY * 1e-9 * (1.0 if dim == 3 else 1.0),
                      LO="Vec3(%r, %r, %r)" % tuple(lo), HI="Vec3(%r, %r, %r)" % tuple(hi),
                      WLO=repr(meta["lo"][ax] * 1e3), WHI=repr(meta["hi"][ax] * 1e3), AX=ax,
                      STEP_MOVE=repr(PLATEN_SPEED * 1e3 * DT), RMAX=1.5, SKIN=SKIN * 1e3)
    p = d / f"{stem}.py"
    p.write_text(script)
    return p


def lammps_data(work, name, meta, path, style):
    """LAMMPS / LIGGGHTS data file: atom_style sphere / granular (id type diameter density x y z)."""
    dim = meta["dimension"]
    parts = read_parts(work, name, dim)
    lo, hi = meta["lo"], meta["hi"]
    pad = [0.5 * (h - l) for l, h in zip(lo, hi)]
    with open(path, "w") as f:
        f.write(f"{name} from bench/peers ({style})\n\n{len(parts)} atoms\n{2 if style == 'liggghts' else 1} atom types\n\n")
        names = ("x", "y", "z")
        for k in range(3):
            if k < dim:
                f.write(f"{lo[k] - pad[k]!r} {hi[k] + pad[k]!r} {names[k]}lo {names[k]}hi\n")
            else:
                f.write(f"-0.005 0.005 zlo zhi\n")
        f.write("\nAtoms\n\n")
        for i, (x, r) in enumerate(parts):
            x3 = list(x) + ([0.0] if dim == 2 else [])
            f.write(f"{i + 1} 1 {2 * r!r} {DENSITY!r} {x3[0]!r} {x3[1]!r} {x3[2]!r}\n")


def lammps_input(work, name, meta, steps):
    dim = meta["dimension"]
    d = work / "lammps"
    d.mkdir(exist_ok=True)
    data = d / f"{name}.data"
    if not data.exists():
        lammps_data(work, name, meta, data, "lammps")
    ax = dim - 1
    axis = "xyz"[ax]
    kn = KN_2D if dim == 2 else KN_3D
    gamma = 1e6 if dim == 2 else 2e6
    nlo = ["0", "0", "0"]
    nhi = ["0", "0", "0"]
    nlo[ax], nhi[ax] = "1", "-1"
    plo = ["0", "0", "0"]
    phi = ["0", "0", "0"]
    plo[ax], phi[ax] = repr(meta["lo"][ax]), repr(meta["hi"][ax])
    mv_lo = ["NULL", "NULL", "NULL"]
    mv_hi = ["NULL", "NULL", "NULL"]
    mv_lo[ax], mv_hi[ax] = "v_dlo", "v_dhi"
    text = template("lammps.in", DIMENSION=dim, BOUNDARY="f f p" if dim == 2 else "f f f", DATA=data.name,
                    DENSITY_SET=f"set type 1 density/disc {DENSITY}" if dim == 2 else "",
                    KN=kn, GAMMA=gamma, MU=FRICTION, SKIN=SKIN, DT=DT, SPEED=PLATEN_SPEED,
                    PLO=" ".join(plo), PHI=" ".join(phi), NLO=" ".join(nlo), NHI=" ".join(nhi),
                    MVLO=" ".join(mv_lo), MVHI=" ".join(mv_hi),
                    NVE="fix nve all nve/sphere disc\nfix e2d all enforce2d" if dim == 2 else "fix nve all nve/sphere",
                    WARMUP=WARMUP, STEPS=steps)
    p = d / f"{name}.in"
    p.write_text(text)
    return p


def stl_plane(path, lo, hi, z, n=10):
    """A square of n x n quads (2 triangles each) at height z, normal +z; ASCII STL."""
    with open(path, "w") as f:
        f.write("solid wall\n")
        hx, hy = (hi[0] - lo[0]) / n, (hi[1] - lo[1]) / n
        for a in range(n):
            for b in range(n):
                x0, y0 = lo[0] + a * hx, lo[1] + b * hy
                for tri in (((x0, y0), (x0 + hx, y0), (x0 + hx, y0 + hy)), ((x0, y0), (x0 + hx, y0 + hy), (x0, y0 + hy))):
                    f.write("facet normal 0 0 1\nouter loop\n")
                    for (px, py) in tri:
                        f.write(f"vertex {px!r} {py!r} {z!r}\n")
                    f.write("endloop\nendfacet\n")
        f.write("endsolid wall\n")


def liggghts_input(work, name, meta, steps):
    d = work / "liggghts"
    d.mkdir(exist_ok=True)
    data = d / f"{name}.data"
    if not data.exists():
        lammps_data(work, name, meta, data, "liggghts")
    lo, hi = meta["lo"], meta["hi"]
    pad = [0.25 * (h - l) for l, h in zip(lo, hi)]
    wl = [lo[0] - pad[0], lo[1] - pad[1]]
    wh = [hi[0] + pad[0], hi[1] + pad[1]]
    stl_plane(d / f"{name}_bottom.stl", wl, wh, lo[2])
    stl_plane(d / f"{name}_top.stl", wl, wh, hi[2])
    text = template("liggghts.in", DATA=data.name, KN=KN_3D, GAMMA=2e6, MU=FRICTION, SKIN=SKIN, DT=DT,
                    BOTTOM=f"{name}_bottom.stl", TOP=f"{name}_top.stl", SPEED=PLATEN_SPEED,
                    WARMUP=WARMUP, STEPS=steps)
    p = d / f"{name}.in"
    p.write_text(text)
    return p


def yade_input(work, name, meta, steps):
    d = work / "yade"
    d.mkdir(exist_ok=True)
    lo, hi = meta["lo"], meta["hi"]
    mean_r = 1.25e-3
    text = template("yade_run.py", CSV=str(work / "specimens" / f"{name}.csv"),
                    BONDS=str(work / "specimens" / f"{name}_bonds.txt"), N=meta["N"],
                    YOUNG=KN_3D / mean_r, COHESION=BOND_3D / mean_r ** 2, DENSITY=DENSITY, MU=FRICTION,
                    DAMPING=DAMPING, DT=DT, SKIN=SKIN, SPEED=PLATEN_SPEED, FACTOR=1 + GAP_TOL / 2e-3 + 1e-4,
                    LO="(%r, %r, %r)" % tuple(lo), HI="(%r, %r, %r)" % tuple(hi), WARMUP=WARMUP, STEPS=steps)
    p = d / f"{name}.py"
    p.write_text(text)
    return p


# ---------------------------------------------------------------------------------------------------
# Running
# ---------------------------------------------------------------------------------------------------
def run_cmd(cmd, cwd, env_extra=None, timeout=3600):
    if RUN_PREFIX:
        timeout = min(timeout, 600)  # a real-time run that hangs holds the cores until then
    env = dict(os.environ)
    env.update(env_extra or {})
    t0 = time.time()
    p = subprocess.run(RUN_PREFIX + list(cmd), cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout + "\n" + p.stderr, time.time() - t0


def max_rss_kib(text):
    m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", text)
    return int(m.group(1)) if m else None


def run_rockdem(work, rockdem, name, meta, steps, threads, parallel_bond=False):
    toml = rockdem_input(work, name, meta, steps, parallel_bond)
    out = work / "runs" / f"rockdem{'_pbond' if parallel_bond else ''}_{name}_t{threads}"
    cmd = ["/usr/bin/time", "-v", rockdem, "run", str(toml), "--out", str(out), "--quiet", "--threads", str(threads)]
    rc, text, wall = run_cmd(cmd, toml.parent, dict(OMP_ENV, OMP_NUM_THREADS=str(threads), OMP_PROC_BIND="false"))
    if rc != 0:
        return {"error": text[-2000:]}
    s = json.loads((out / "summary.json").read_text())
    timed_steps = s["steps"] - 1
    seconds = s["wall_seconds"] - s["wall_seconds_first_step"]
    note = (f"bonds {s['bonds_initial']} (list {meta['bonds']})" if meta["bonds"] is not None
            else f"bonds {s['bonds_initial']}")
    if meta["bonds"] is not None and s["bonds_initial"] != meta["bonds"]:
        note += " MISMATCH"
    note += f", broken {s['bonds_broken']}, rebuilds {s['neighbour_rebuilds']}, contacts at end {s['contacts']}"
    return {"seconds": seconds, "steps": timed_steps, "rss_mib": (max_rss_kib(text) or 0) / 1024.0,
            "process_s": wall, "note": note}


def run_esys(work, name, meta, steps, ranks, moments=False):
    script = esys_input(work, name, meta, steps, ranks, moments)
    cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks + 1), "esysparticle", script.name]
    rc, text, wall = run_cmd(cmd, script.parent, ENV_MPI)
    m = re.search(r"ESYS_TIMED steps=(\d+) seconds=([0-9.eE+-]+)", text)
    if rc != 0 or not m:
        return {"error": text[-2000:]}
    note = f"{ranks} worker(s) + master = {ranks + 1} processes"
    left = script.with_name(script.stem + "_bonds_left.dat")
    if left.exists() and left.read_text().split():
        note += f", bonds {meta['bonds']} at start, {float(left.read_text().split()[-1]):.0f} at the end"
        left.unlink()
    return {"seconds": float(m.group(2)), "steps": int(m.group(1)), "process_s": wall, "note": note}


def run_lammps_like(work, name, meta, steps, ranks, code):
    inp = lammps_input(work, name, meta, steps) if code == "lammps" else liggghts_input(work, name, meta, steps)
    exe = shutil.which("lmp") or "lmp" if code == "lammps" else shutil.which("liggghts") or "liggghts"
    cmd = ["mpirun", "--allow-run-as-root", "-np", str(ranks), exe, "-in", inp.name, "-log", f"log_{name}_{ranks}.lammps"]
    rc, text, wall = run_cmd(cmd, inp.parent, ENV_MPI)
    loops = re.findall(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps", text)
    if rc != 0 or len(loops) < 2:
        return {"error": text[-2000:]}
    t, _, n = loops[-1]
    contacts = re.findall(r"CONTACTS_PER_PARTICLE ([0-9.eE+-]+)", text)
    note = f"{ranks} MPI rank(s)"
    if contacts:
        note += f", contacts/particle start {float(contacts[0]):.2f} end {float(contacts[-1]):.2f}"
    return {"seconds": float(t), "steps": int(n), "process_s": wall, "note": note}


def run_yade(work, name, meta, steps, threads):
    script = yade_input(work, name, meta, steps)
    exe = shutil.which("yade") or "yade"
    cmd = [exe, "-j", str(threads), "-n", "-x", script.name]
    rc, text, wall = run_cmd(cmd, script.parent, dict(OMP_ENV, OMP_NUM_THREADS=str(threads)))
    m = re.search(r"YADE_TIMED steps=(\d+) seconds=([0-9.eE+-]+) bonds_start=(\d+) bonds_end=(\d+)", text)
    if not m:
        return {"error": text[-2000:]}
    return {"seconds": float(m.group(2)), "steps": int(m.group(1)), "process_s": wall,
            "note": f"{threads} OpenMP thread(s), bonds at start {m.group(3)}, at end {m.group(4)} (list {meta['bonds']})"}


def one_run(work, rockdem, code, name, meta, steps, threads):
    if code in ("rockdem", "rockdem-pbond"):
        return run_rockdem(work, rockdem, name, meta, steps, threads, parallel_bond=code == "rockdem-pbond")
    if code in ("esys", "esys-rotbond"):
        return run_esys(work, name, meta, steps, threads, moments=code == "esys-rotbond")
    if code in ("lammps", "liggghts"):
        return run_lammps_like(work, name, meta, steps, threads, code)
    if code == "yade":
        return run_yade(work, name, meta, steps, threads)
    raise ValueError(code)


def available(code):
    exe = {"rockdem": None, "rockdem-pbond": None, "esys": "esysparticle", "esys-rotbond": "esysparticle",
           "yade": "yade", "lammps": "lmp", "liggghts": "liggghts"}[code]
    return exe is None or shutil.which(exe) is not None


def cmd_run(work, rockdem, args):
    cases = args.cases.split(",") if args.cases else list(CASES)
    codes = args.codes.split(",") if args.codes else CODES
    runs = 1 if args.quick else args.runs
    results = []
    header = (f"{os.cpu_count()} cores, {cpu_model()}, {mem_gib():.0f} GiB; OMP_WAIT_POLICY "
              f"{OMP_ENV.get('OMP_WAIT_POLICY', 'unset')} for rockdem and YADE; "
              f"{' '.join(RUN_PREFIX) + ' for every timed run; ' if RUN_PREFIX else ''}"
              f"started {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, load average {loadavg()}")
    log("== " + header)
    plan = []  # (code, case run, [requested cases it stands for that the code cannot run])
    stands = {}
    for code in codes:
        if not available(code):
            log(f"== {code}: not installed, skipped")
            continue
        for case in cases:
            if case not in CASES:
                raise SystemExit(f"unknown case {case}; known: {', '.join(CASES)}")
            run_case = case if code in CASES[case][5] else NEAREST.get(code, {}).get(case)
            if run_case is None:
                log(f"== {code} cannot run {case} (rockdem only), skipped")
                continue
            if (code, run_case) not in stands:
                stands[(code, run_case)] = []
                plan.append((code, run_case, run_case))
            if run_case != case:
                stands[(code, run_case)].append(case)
    # The codes of one case and thread count take turns (run 1 of each, then run 2 of each, ...), so that
    # they share the same spells of machine load.
    configs = []
    for code, case, run_case in plan:
        if run_case is not None and run_case not in configs:
            configs.append(run_case)
    for run_case in configs:
        meta = load_case(work, run_case)
        steps = CASES[run_case][4] if args.quick else CASES[run_case][3]
        steps = max(2, int(round(steps * args.steps_scale)))
        n_runs = min(runs, args.runs_1m) if run_case == "M1" else runs
        group = [(code, case) for code, case, rc in plan if rc == run_case]
        if "rockdem" in codes and not any(c == "rockdem" for c, _ in group):
            group.insert(0, ("rockdem", run_case))  # the reference for a peer's substitute case
        for threads in [int(t) for t in args.threads.split(",")]:
            acc = {code: {"samples": [], "rows": [], "err": None, "load0": loadavg()} for code, _ in group}
            for k in range(n_runs):
                for code, _ in group:
                    a = acc[code]
                    if a["err"] is not None:
                        continue
                    r = one_run(work, rockdem, code, run_case, meta, steps, threads)
                    if "error" in r:
                        a["err"] = r["error"]
                        log(f"   {code} {run_case} threads={threads}: FAILED\n{r['error']}")
                        continue
                    a["samples"].append(r["seconds"])
                    a["rows"].append(r)
                    log(f"   {code} {run_case} threads={threads} run {k + 1}/{n_runs}: {r['steps']} steps in "
                        f"{r['seconds']:.3f} s = {meta['N'] * r['steps'] / r['seconds']:.3g} particle-steps/s "
                        f"(load {loadavg()}) {r.get('note', '')}")
            for code, case in group:
                a = acc[code]
                rows, samples = a["rows"], a["samples"]
                res = {"code": code, "case": case, "stands_for": stands.get((code, run_case), []), "run_case": run_case, "N": meta["N"], "threads": threads,
                       "steps": rows[0]["steps"] if rows else steps, "load": f"{a['load0']} -> {loadavg()}"}
                if a["err"] is not None:
                    err = a["err"].strip()
                    res["error"] = err.splitlines()[-1][:200] if err else "failed"
                if samples:
                    med = statistics.median(samples)
                    res.update({"runs": len(samples), "median_s": med, "min_s": min(samples), "max_s": max(samples),
                                "rate": meta["N"] * res["steps"] / med, "note": rows[-1].get("note", ""),
                                "rss_mib": max((r.get("rss_mib") or 0) for r in rows) or None})
                results.append(res)
            (work / "results.json").write_text(json.dumps({"header": header, "results": results}, indent=1))
    footer = f"finished {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, load average {loadavg()}"
    (work / "results.json").write_text(json.dumps({"header": header, "footer": footer, "scale": args.steps_scale,
                                                   "results": results}, indent=1))
    table = make_table(results, header, footer, args.quick, args.steps_scale)
    (work / "peers_table.md").write_text(table)
    log("\n" + table)
    log(f"== table written to {work / 'peers_table.md'}")


def cpu_model():
    for line in Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return "unknown CPU"


def mem_gib():
    for line in Path("/proc/meminfo").read_text().splitlines():
        if line.startswith("MemTotal"):
            return int(line.split()[1]) / 1024 / 1024
    return 0


def make_table(results, header, footer, quick, scale=1.0):
    """The short table (one line per code, case and thread count), then the details of each line."""
    def rates(code):
        return {(r["run_case"], r["threads"]): r["rate"] for r in results if r.get("code") == code and r.get("rate")}
    ref, ref_pbond = rates("rockdem"), rates("rockdem-pbond")
    thr_name = {"esys": "{} worker(s) + master", "esys-rotbond": "{} worker(s) + master", "lammps": "{} MPI",
                "liggghts": "{} MPI", "yade": "{} OpenMP", "rockdem": "{} OpenMP", "rockdem-pbond": "{} OpenMP"}
    short = [f"Machine: {header}; {footer}; steps x {scale:g}." +
             (" QUICK run (1 run each, fewer steps): not for quoting." if quick else ""),
             "",
             "| code | case | N | threads/ranks | steps timed | particle-steps/s (median) | rockdem / code | "
             "rockdem-pbond / code | rockdem peak RSS | load average (1 min) before -> after |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    detail = ["", "| code | case | threads/ranks | runs | median s (min-max) | model | notes |", "|---|---|---|---|---|---|---|"]
    for r in results:
        code = r["code"]
        case = r["run_case"]
        if r.get("stands_for"):
            case += f" (also for {', '.join(r['stands_for'])}: no 2D)"
        thr = thr_name[code].format(r["threads"])
        load = r["load"].split(" -> ")
        load = f"{load[0].split()[0]} -> {load[1].split()[0]}" if len(load) == 2 else r["load"]
        if "rate" not in r:
            short.append(f"| {code} | {case} | {r['N']:,} | {thr} | {r['steps']} | failed | | | | {load} |")
            detail.append(f"| {code} | {case} | {thr} | 0 | failed: {r.get('error', '')} | {ALL_CODES_NOTE[code]} | |")
            continue
        def ratio(reference):
            rr = reference.get((r["run_case"], r["threads"]))
            return f"{rr / r['rate']:.2f}" if rr else "—"
        rss = f"{r['rss_mib']:.0f} MiB" if code.startswith("rockdem") and r.get("rss_mib") else ""
        short.append(f"| {code} | {case} | {r['N']:,} | {thr} | {r['steps']} | {r['rate']:.3g} | {ratio(ref)} | "
                     f"{ratio(ref_pbond)} | {rss} | {load} |")
        detail.append(f"| {code} | {case} | {thr} | {r['runs']} | {r['median_s']:.3f} ({r['min_s']:.3f}-{r['max_s']:.3f}) | "
                      f"{ALL_CODES_NOTE[code]} | {r.get('note', '')} |")
    return "\n".join(short + detail) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("command", choices=["specimens", "run", "table"])
    ap.add_argument("work", type=Path)
    ap.add_argument("rockdem", nargs="?")
    ap.add_argument("--quick", action="store_true", help="1 run each, fewer steps (development)")
    ap.add_argument("--cases", help="comma-separated subset of " + ",".join(CASES))
    ap.add_argument("--codes", help="comma-separated subset of " + ",".join(CODES + MOMENT_CODES) +
                    f" (default {','.join(CODES)})")
    ap.add_argument("--runs", type=int, default=3, help="runs per configuration (median taken; default 3)")
    ap.add_argument("--runs-1m", type=int, default=3, help="at most this many runs of the 1M-sphere case")
    ap.add_argument("--realtime", action="store_true",
                    help="run every timed command under `chrt --fifo 1` (root; a machine loaded by other work)")
    ap.add_argument("--omp-wait-policy", default="auto", choices=["auto", "passive", "active", "default"],
                    help="OMP_WAIT_POLICY for rockdem and YADE (default auto: passive when the machine is loaded, "
                         "else unset; 'default': leave it unset)")
    ap.add_argument("--threads", default="1,2", help="thread/rank counts to run (default 1,2)")
    ap.add_argument("--steps-scale", type=float, default=1.0,
                    help="multiply every case's steps (default 1: A2k 10000, A96k 500, B49k 500, M1 1000)")
    args = ap.parse_args()
    work = args.work.resolve()
    policy = args.omp_wait_policy
    if policy == "auto":
        policy = "passive" if os.getloadavg()[0] >= (os.cpu_count() or 1) else "default"
        print(f"== --omp-wait-policy auto: load {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores -> {policy}")
    OMP_ENV.clear()
    RUN_PREFIX[:] = ["chrt", "--fifo", "1"] if args.realtime else []
    if policy != "default":
        OMP_ENV["OMP_WAIT_POLICY"] = policy
    if args.rockdem:
        args.rockdem = str(Path(args.rockdem).resolve())
    if args.command == "specimens":
        cmd_specimens(work, args.rockdem)
    elif args.command == "run":
        cmd_run(work, args.rockdem, args)
    else:
        data = json.loads((work / "results.json").read_text())
        print(make_table(data["results"], data["header"], data.get("footer", ""), False, data.get("scale", 1.0)))


if __name__ == "__main__":
    sys.exit(main())
