#!/usr/bin/env python3
"""The inputs bench/peers/peers.py writes for the moment-carrying bonds, checked against numbers worked out by
hand (CTest cli.bench_peers_inputs; standard library only).

  test_peers_inputs.py ROCKDEM WORK

On a row of 4 touching particles (r = 1 mm, 3 bonds) in 2D and 3D:
- esys-rotbond's RotBond springs and break moments in ESyS's mm-kg-s units: 2D (1 mm thick discs)
  kb = kn t Rb^2 / 6, kt = 2 kb, Mb = R t Rb / 3, Mt = 2 Mb; 3D kb = kn Rb^2 / 8, kt = kn Rb^2 / 4,
  Mb = R Rb / 4, Mt = R Rb / 2 (kn the common normal stiffness, R the common bond strength, Rb = 7/6 mm);
  esys keeps kb = kt = 0;
- rockdem-pbond's keys: contact springs kn/2, kb_n A = kb_s A = kn/2 and sigma_c A = c A = R at Rb (A = 2 Rb
  in 2D, pi Rb^2 in 3D); the walls keep kn;
- rockdem reads the brittle input and the parallel-bond input and bonds the 3 pairs of the list.
"""
import json
import math
import re
import subprocess
import sys
import tomllib
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import peers  # noqa: E402

RB = 7.0 / 6.0 * 1e-3  # m, the bond radius both moment-carrying inputs use


def close(name, got, want, rel=1e-12):
    if not math.isclose(got, want, rel_tol=rel):
        raise SystemExit(f"FAIL {name}: {got!r}, expected {want!r}")
    print(f"ok   {name} = {got:.10g}")


def esys_values(script):
    text = script.read_text()
    return {k: float(re.search(rf"\b{k}=([0-9.eE+-]+)", text).group(1))
            for k in ("normalK", "torsionK", "bendingK", "normalBrkForce", "torsionBrkForce", "bendingBrkForce")}


def check(rockdem, work, dim):
    name = f"row{dim}d"
    (work / "specimens").mkdir(parents=True, exist_ok=True)
    parts = [([2e-3 * k] + [0.0] * (dim - 1), 1e-3) for k in range(4)]
    bonds = peers.find_bonds(parts, dim, peers.GAP_TOL)
    if bonds != [(0, 1), (1, 2), (2, 3)]:
        raise SystemExit(f"FAIL {name}: bonds {bonds}")
    meta = peers.write_case(work, name, parts, bonds, dim)

    kn = peers.KN_2D if dim == 2 else peers.KN_3D
    strength = peers.BOND_2D if dim == 2 else peers.BOND_3D
    # ESyS: mm-kg-s; a moment of 1 N m is 1e6 kg mm^2/s^2, a force of 1 N 1e3 kg mm/s^2; 2D discs 1 mm thick.
    t = 1e-3 if dim == 2 else 1.0
    kb, mb = (kn * t * RB ** 2 / 6, strength * t * RB / 3) if dim == 2 else (kn * RB ** 2 / 8, strength * RB / 4)
    e = esys_values(peers.esys_input(work, name, meta, 10, 1, moments=True))
    close(f"{name} esys-rotbond normalK [kg/s^2]", e["normalK"], kn * t)
    close(f"{name} esys-rotbond bendingK [kg mm^2/s^2]", e["bendingK"], kb * 1e6)
    close(f"{name} esys-rotbond torsionK [kg mm^2/s^2]", e["torsionK"], 2 * kb * 1e6)
    close(f"{name} esys-rotbond bendingBrkForce [kg mm^2/s^2]", e["bendingBrkForce"], mb * 1e6)
    close(f"{name} esys-rotbond torsionBrkForce [kg mm^2/s^2]", e["torsionBrkForce"], 2 * mb * 1e6)
    e0 = esys_values(peers.esys_input(work, name, meta, 10, 1, moments=False))
    if e0["bendingK"] != 0 or e0["torsionK"] != 0:
        raise SystemExit(f"FAIL {name}: esys has bending/torsion springs {e0}")
    print(f"ok   {name} esys: bendingK = torsionK = 0")

    area = 2 * RB if dim == 2 else math.pi * RB ** 2
    for parallel_bond in (False, True):
        toml = peers.rockdem_input(work, name, meta, 3, parallel_bond)
        rock, wall = tomllib.loads(toml.read_text())["interactions"]
        close(f"{name} rockdem wall normal_stiffness", wall["normal_stiffness"], kn)
        close(f"{name} rockdem rock normal_stiffness", rock["normal_stiffness"], kn / 2 if parallel_bond else kn)
        if parallel_bond:
            if rock["model"] != "parallel_bond":
                raise SystemExit(f"FAIL {name}: model {rock.get('model')}")
            close(f"{name} rockdem-pbond kb_n A [N/m]", rock["bond_normal_stiffness"] * area, kn / 2)
            close(f"{name} rockdem-pbond kb_s A [N/m]", rock["bond_shear_stiffness"] * area, kn / 2)
            close(f"{name} rockdem-pbond sigma_c A [N]", rock["bond_tensile_strength"] * area, strength)
            close(f"{name} rockdem-pbond c A [N]", rock["bond_cohesion"] * area, strength)
        else:
            close(f"{name} rockdem bond_tensile_strength [N]", rock["bond_tensile_strength"], strength)
        out = work / f"{toml.stem}_run"
        p = subprocess.run([rockdem, "run", str(toml), "--out", str(out), "--quiet", "--threads", "1"],
                           capture_output=True, text=True)
        if p.returncode != 0:
            raise SystemExit(f"FAIL {name}: rockdem run {toml.name}: exit {p.returncode}\n{p.stderr}")
        s = json.loads((out / "summary.json").read_text())
        if s["bonds_initial"] != 3 or s["steps"] != 3:
            raise SystemExit(f"FAIL {name}: {toml.name}: {s['bonds_initial']} bonds, {s['steps']} steps")
        print(f"ok   {name} rockdem {toml.name}: 3 bonds, 3 steps")


def main():
    rockdem, work = sys.argv[1], Path(sys.argv[2]).resolve()
    for dim in (2, 3):
        check(rockdem, work, dim)
    print("all ok")


if __name__ == "__main__":
    main()
