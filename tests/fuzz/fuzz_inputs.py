#!/usr/bin/env python3
"""A seeded fuzzer of everything rockdem reads: scenario files, specimen CSV files, STL tool meshes and
checkpoints.

Each case is a mutated copy of a valid input, run as a user would run it, in its own process:

    rockdem run CASE.toml --out OUT --quiet --threads 1 --stop-after-steps 30    (checkpoints: --restart)

and judged by what came back:
  - never a crash (a signal, a sanitizer report), a hang (over --timeout seconds), or an escaped library
    exception ("run failed: std::bad_alloc", "basic_string", ...);
  - exit 2 always with a message starting "error: " and no summary.json;
  - a case made to be invalid (a negative radius, a NaN density, a duplicate interaction, a truncated STL
    file, a checkpoint whose checksum no longer matches, ...) must be refused with exit 2, never exit 0;
  - a case made to be valid (a CSV file with a UTF-8 byte-order mark) must run (exit 0).
A random mutation (deleted, duplicated or truncated lines, odd numbers, random bytes, flipped bits) may go
either way, as long as it does so cleanly.

The bases are made cheap first: 16-particle generated specimens with few packing sweeps, and at most 30 steps
of each run. The same seed gives the same cases. Usage (CTest runs it as fuzz.inputs):

    /usr/bin/python3 tests/fuzz/fuzz_inputs.py --rockdem build/rockdem --examples examples [--seed 1] [--cases 1000]
"""
import argparse
import os
import random
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor

STEPS = 30
# What an exception that escaped rockdem's own checks looks like after "run failed: ".
ESCAPED = re.compile(r"std::|bad_alloc|basic_string|vector::|stoi|stod|stol|filesystem error|out_of_range|"
                     r"invalid_argument|length_error")
SANITIZER = re.compile(r"AddressSanitizer|UndefinedBehaviorSanitizer|runtime error:|LeakSanitizer")


class Case:
    """One fuzz input: its files (name -> bytes, the first is the scenario), the arguments after `run`, and
    what must happen: "refuse" (exit 2), "accept" (exit 0) or "any" (0, 1 or 2, cleanly)."""

    def __init__(self, family, what, files, expect="any", restart=None):
        self.family, self.what, self.files, self.expect, self.restart = family, what, files, expect, restart


# ---------------------------------------------------------------------------------------------- bases
def rockdem_text(exe, *args):
    return subprocess.run([exe, *args], check=True, capture_output=True, text=True).stdout


def shrink(text):
    """A generated specimen of 16 particles with 10 growth sweeps and no relaxation."""
    out = []
    for line in text.splitlines():
        if re.match(r"^\s*(growth_sweeps|relaxation_sweeps)\s*=", line):
            continue
        if re.match(r"^\s*(count|solid_fraction)\s*=", line):
            out.append("count = 16")
            continue
        out.append(line)
        if line.startswith("[specimen]"):
            out += ["growth_sweeps = 10", "relaxation_sweeps = 0"]
    return "\n".join(out) + "\n"


def table(text, header):
    """The [header] table's text span (start, end) in text, or None."""
    m = re.search(r"^\[" + re.escape(header) + r"\]\s*$", text, re.M)
    if not m:
        return None
    n = re.search(r"^\[", text[m.end():], re.M)
    return m.start(), (m.end() + n.start()) if n else len(text)


def replace_table(text, header, body):
    span = table(text, header)
    return text[:span[0]] + body + text[span[1]:]


def hex_lattice_csv(columns=4, rows=4, radius=0.001, material=None):
    """A small hexagonal lattice of touching discs as a specimen CSV."""
    lines = ["x,y,radius" + (",material" if material else "")]
    for r in range(rows):
        for c in range(columns):
            x = (2 * c + (r % 2)) * radius + radius
            y = r * radius * 3 ** 0.5 + radius
            lines.append(f"{x:.9g},{y:.9g},{radius:.9g}" + (f",{material}" if material else ""))
    return "\n".join(lines) + "\n"


def wedge_triangles(width=0.015, length=0.01, height=0.01, rake_deg=30.0):
    """A closed wedge (a triangular prism along y, outward normals) cutting towards +x: its lowest edge is the
    cutting edge, the rake face leans back from it by the rake angle. In metres."""
    import math
    t = math.tan(math.radians(rake_deg))
    a = (0.0, 0.0)                          # the cutting edge (x, z)
    b = (-height * t, height)               # top of the rake face
    c = (-height * t - length, height)      # top of the back
    y0, y1 = -width / 2, width / 2
    p = lambda xz, y: (xz[0], y, xz[1])
    tris = [(p(a, y0), p(b, y0), p(c, y0)), (p(a, y1), p(c, y1), p(b, y1))]  # the two ends
    for u, v in ((a, b), (b, c), (c, a)):   # the three sides, two triangles each
        tris += [(p(u, y0), p(v, y1), p(v, y0)), (p(u, y0), p(u, y1), p(v, y1))]
    return tris


def ascii_stl(tris):
    lines = ["solid wedge"]
    for t in tris:
        lines += ["  facet normal 0 0 0", "    outer loop"]
        lines += [f"      vertex {x:.9g} {y:.9g} {z:.9g}" for x, y, z in t]
        lines += ["    endloop", "  endfacet"]
    lines.append("endsolid wedge")
    return "\n".join(lines) + "\n"


def binary_stl(tris):
    data = bytearray(b"binary wedge".ljust(80, b" "))
    data += struct.pack("<I", len(tris))
    for t in tris:
        data += struct.pack("<3f", 0, 0, 0)
        for v in t:
            data += struct.pack("<3f", *v)
        data += b"\0\0"
    return bytes(data)


def fnv1a(data):
    h = 0xcbf29ce484222325
    for b in data:
        h = ((h ^ b) * 0x100000001b3) & 0xffffffffffffffff
    return h


# The checkpoint header (io/checkpoint.hpp): magic 12, version 4, endian 4, dimension 4, particles 8,
# fingerprint 8, payload size 8, payload checksum 8 (FNV-1a of the payload), then the payload.
CHECKPOINT_HEADER = 56


def with_checksum(data):
    data = bytearray(data)
    payload = bytes(data[CHECKPOINT_HEADER:])
    struct.pack_into("<Q", data, 40, len(payload))
    struct.pack_into("<Q", data, 48, fnv1a(payload))
    return bytes(data)


# ----------------------------------------------------------------------------------------- mutations
ODD_NUMBERS = ["-1", "0", "1e308", "-1e308", "1e-300", "nan", "inf", "-inf", "\"x\"", "9223372036854775807",
               "99999999999999999999999", "[]", "true", "1e30"]


def random_text_mutation(rng, text):
    """One random edit of a text file; returns (text, what)."""
    lines = text.splitlines()
    if not lines:
        return "x", "empty"
    k = rng.randrange(len(lines))
    kind = rng.randrange(9)
    if kind == 0:
        del lines[k]
        what = f"deleted line {k + 1}"
    elif kind == 1:
        lines.insert(k, lines[k])
        what = f"duplicated line {k + 1}"
    elif kind == 2:
        numbers = list(re.finditer(r"-?\d+\.?\d*(e-?\d+)?", lines[k]))
        if numbers:
            m = rng.choice(numbers)
            value = rng.choice(ODD_NUMBERS)
            lines[k] = lines[k][:m.start()] + value + lines[k][m.end():]
            what = f"line {k + 1}: a number replaced by {value}"
        else:
            lines[k] = lines[k] + rng.choice(ODD_NUMBERS)
            what = f"line {k + 1}: appended an odd value"
    elif kind == 3:
        cut = rng.randrange(len(text) + 1)
        return text[:cut], f"truncated at byte {cut}"
    elif kind == 4:
        noise = "".join(chr(rng.randrange(1, 256)) for _ in range(rng.randrange(1, 12)))
        pos = rng.randrange(len(lines[k]) + 1)
        lines[k] = lines[k][:pos] + noise + lines[k][pos:]
        what = f"line {k + 1}: random bytes inserted"
    elif kind == 5:
        j = rng.randrange(len(lines))
        lines[k], lines[j] = lines[j], lines[k]
        what = f"swapped lines {k + 1} and {j + 1}"
    elif kind == 6:
        headers = [i for i, l in enumerate(lines) if l.startswith("[")]
        if headers:
            i = rng.choice(headers)
            lines[i] = rng.choice(["[simulaton]", "[specimn]", "[[materials]]", "[[interactions]]", "[scenario]",
                                   "[output]", "[bonding]", "[x.y.z]", "[", "[[walls]]"])
            what = f"line {i + 1}: table header changed"
        else:
            lines[k] = "[" + lines[k]
            what = f"line {k + 1}: '[' prepended"
    elif kind == 7:
        strings = list(re.finditer(r'"[^"]*"', lines[k]))
        if strings:
            m = rng.choice(strings)
            value = rng.choice(['""', '"x"', '"3d"', '"auto"', '"cutting"', '"pick"', '"stl"', '"/dev/zero"',
                                '"."', '"' + "a" * 5000 + '"'])
            lines[k] = lines[k][:m.start()] + value + lines[k][m.end():]
            what = f"line {k + 1}: a string replaced"
        else:
            lines.insert(k, lines[k])
            what = f"duplicated line {k + 1}"
    else:
        value = rng.choice(ODD_NUMBERS)
        key = rng.choice(["radius", "density", "normal_stiffness", "time_step", "duration", "speed", "depth",
                          "seed", "count", "thickness", "output_interval", "damping", "loading_speed"])
        lines.insert(k + 1, f"{key} = {value}")
        what = f"after line {k + 1}: '{key} = {value}' inserted"
    return "\n".join(lines) + "\n", what


def random_bytes_mutation(rng, data, keep=0):
    """Flip, overwrite, insert or delete bytes of a binary file past its first `keep` bytes."""
    data = bytearray(data)
    kind = rng.randrange(4)
    pos = rng.randrange(keep, len(data)) if len(data) > keep else keep
    if kind == 0 and pos < len(data):
        data[pos] ^= 1 << rng.randrange(8)
        return bytes(data), f"bit flipped at byte {pos}"
    if kind == 1 and pos + 8 <= len(data):
        value = rng.choice([float("nan"), float("inf"), -1.0, 0.0, 1e300, -1e300, 1e-300])
        data[pos:pos + 8] = struct.pack("<d", value)
        return bytes(data), f"8 bytes at {pos} overwritten by {value}"
    if kind == 2:
        return bytes(data[:pos]), f"truncated at byte {pos}"
    data[pos:pos] = bytes(rng.randrange(256) for _ in range(rng.randrange(1, 9)))
    return bytes(data), f"bytes inserted at {pos}"


def set_key(text, key, value):
    """text with the first assignment of `key` set to value, or None if there is none."""
    m = re.search(r"^(\s*" + re.escape(key) + r"\s*=\s*)([^#\n]*)", text, re.M)
    if not m:
        return None
    return text[:m.start(2)] + value + " " + text[m.end(2):]


# Keys given a value that must be refused, wherever a base has them.
INVALID_VALUES = {
    "radius_min": ["-1", "0", "nan", "inf", "1e308"],
    "radius_max": ["-1", "0", "nan", "inf", "1e308"],
    "density": ["-1", "0", "nan", "inf", "1e-300", "1e300"],
    "normal_stiffness": ["-1", "nan", "inf", "1e300"],
    "shear_stiffness": ["-1", "nan", "inf"],
    "friction_coefficient": ["-1", "nan", "inf"],
    "bond_tensile_strength": ["-1", "nan"],
    "translational_damping": ["-0.5", "1.5", "nan"],
    "time_step": ["1e-300", "-1", "nan", "0"],
    "duration": ["-1", "0", "nan", "inf", "1e300"],
    "loading_speed": ["1e-300", "-1", "nan", "0"],
    "speed": ["1e-300", "-1", "nan", "0"],
    "depth": ["-1", "nan", "1e9"],
    "thickness": ["-1", "0", "nan"],
    "output_interval": ["-1", "0"],
    "size": ["[1e9, 1e9]", "[nan, 1]", "[-1, 1]"],
    "tool_scale": ["1e300", "-1", "0", "nan"],
}


def invalid_scenario_mutations(text):
    """Every edit of text that makes a scenario that must be refused: (text, what)."""
    out = []
    for key, values in INVALID_VALUES.items():
        for v in values:
            t = set_key(text, key, v)
            if t is not None:
                out.append((t, f"{key} = {v}"))
    t = re.sub(r"^\[simulation\]", "[simulaton]", text, count=1, flags=re.M)
    if t != text:
        out.append((t, "misspelt table header [simulaton]"))
    t = re.sub(r"^\[specimen\]", "[specimn]", text, count=1, flags=re.M)
    if t != text:
        out.append((t, "misspelt table header [specimn]"))
    span = table(text, "simulation")
    if span:
        out.append((text[:span[1]] + "frobnicate = 1\n" + text[span[1]:], "unknown key simulation.frobnicate"))
    m = re.search(r"^\[\[interactions\]\]\n(?:(?!^\[).*\n?)*", text, re.M)
    if m:
        out.append((text + "\n" + m.group(0), "a second [[interactions]] for the same materials"))
    out.append(("[" + ".".join(["a"] * 20000) + "]\n" + text, "a table header nested 20000 levels deep"))
    out.append(("a" + ".a" * 20000 + " = 1\n" + text, "a dotted key nested 20000 levels deep"))
    out.append(("x = " + "[" * 20000 + "]" * 20000 + "\n" + text, "an array nested 20000 levels deep"))
    for include in ['"."', '"/dev/zero"', '"no_such_file.toml"']:
        out.append((f"include = [{include}]\n" + text, f"include = [{include}]"))
    return out


# -------------------------------------------------------------------------------------------- corpus
def make_cases(exe, examples, seed, count, work):
    rng = random.Random(seed)
    names = [l.split()[0] for l in rockdem_text(exe, "list").splitlines() if l.strip()]
    bases = [(f"builtin:{n}", shrink(rockdem_text(exe, "show", n))) for n in names]
    for f in sorted(os.listdir(examples)):
        if f.endswith(".toml"):
            with open(os.path.join(examples, f)) as fh:
                bases.append((f"examples/{f}", shrink(fh.read())))
    materials = {}
    mdir = os.path.join(examples, "materials")
    for f in sorted(os.listdir(mdir)) if os.path.isdir(mdir) else []:
        with open(os.path.join(mdir, f), "rb") as fh:
            materials[f"materials/{f}"] = fh.read()

    # Shares of the cases: scenarios 50% (random 35%, invalid 15%), CSV 15%, STL 15%, checkpoints 20%.
    n_invalid_scenario = count * 15 // 100
    n_csv, n_stl, n_checkpoint = count * 15 // 100, count * 15 // 100, count * 20 // 100
    n_random_scenario = count - n_invalid_scenario - n_csv - n_stl - n_checkpoint
    cases = []

    def scenario_files(text):
        return {"case.toml": text.encode(), **materials}

    for _ in range(n_random_scenario):
        name, text = rng.choice(bases)
        what = []
        for _ in range(1 + rng.randrange(3)):
            text, w = random_text_mutation(rng, text)
            what.append(w)
        cases.append(Case("scenario", f"{name}: " + "; ".join(what), scenario_files(text)))

    invalid = [(name, t, w) for name, base in bases for t, w in invalid_scenario_mutations(base)]
    rng.shuffle(invalid)
    for name, t, w in invalid[:n_invalid_scenario]:
        cases.append(Case("scenario", f"{name}: {w}", scenario_files(t), "refuse"))

    # CSV: the shrunk paper-compression with its specimen read from a 16-disc hexagonal lattice.
    compression = shrink(rockdem_text(exe, "show", "paper-compression"))
    csv_scenario = replace_table(compression, "specimen", '[specimen]\nfile = "specimen.csv"\nmaterial = "rock"\n\n')
    csv_base = hex_lattice_csv()
    csv_rows = csv_base.splitlines()
    csv_fixed = [
        ("\n".join(csv_rows + [csv_rows[3]]) + "\n", "a row repeated (two coincident particles)", "refuse"),
        (csv_base.replace("0.001\n", "0.001abc\n", 1), "a number with trailing garbage", "refuse"),
        (csv_base.replace("\n", ",7\n", 3).replace("x,y,radius,7", "x,y,radius", 1), "rows with more columns than the header", "refuse"),
        ("x,y,z,radius\n" + "\n".join(r.rsplit(",", 1)[0] + ",0.0," + r.rsplit(",", 1)[1] for r in csv_rows[1:]) + "\n",
         "a 3D file (x,y,z,radius) in a 2D scenario", "refuse"),
        (csv_base.replace(",0.001\n", ",-0.001\n", 1), "a negative radius", "refuse"),
        (csv_base.replace(",0.001\n", ",nan\n", 1), "a NaN radius", "refuse"),
        (csv_base.replace(",0.001\n", ",1e308\n", 1), "a radius of 1e308", "refuse"),
        ("\ufeff" + csv_base, "a UTF-8 byte-order mark", "accept"),
        (csv_base, "the lattice, intact", "accept"),
        ("", "an empty file", "refuse"),
        ("x,y,radius\n", "a header and no rows", "refuse"),
    ]
    for text, what, expect in csv_fixed:
        cases.append(Case("csv", what, {"case.toml": csv_scenario.encode(), "specimen.csv": text.encode()}, expect))
    for _ in range(n_csv - len(csv_fixed)):
        text, w = random_text_mutation(rng, csv_base)
        cases.append(Case("csv", w, {"case.toml": csv_scenario.encode(), "specimen.csv": text.encode("utf-8", "surrogateescape")}))

    # STL: the shrunk 3D wedge cut with its tool read from a mesh of the same wedge.
    wedge = shrink(rockdem_text(exe, "show", "cutting-3d-wedge"))
    stl_scenario = re.sub(r'^tool\s*=\s*"wedge".*$', 'tool = "stl"\ntool_file = "tool.stl"', wedge, count=1, flags=re.M)
    stl_scenario = re.sub(r'^(clearance_angle_deg|tip_radius|wear_flat|tool_width)\s*=.*\n', "", stl_scenario, flags=re.M)
    tris = wedge_triangles()
    ascii_base, binary_base = ascii_stl(tris), binary_stl(tris)
    stl_fixed = [
        (ascii_base.rsplit("  facet", 1)[0].encode(), "ASCII cut off between facets, no endsolid", "refuse"),
        (ascii_base[:len(ascii_base) // 2].encode(), "ASCII cut off inside a facet", "refuse"),
        (ascii_base.replace("vertex 0 ", "vertex 1e30 ", 1).encode(), "ASCII coordinate 1e30", "refuse"),
        (ascii_base.replace("vertex 0 ", "vertex nan ", 1).encode(), "ASCII coordinate nan", "refuse"),
        (binary_base[:-10], "binary cut off", "refuse"),
        (binary_base[:80] + struct.pack("<I", len(tris) + 1) + binary_base[84:], "binary triangle count too high", "refuse"),
        (binary_base[:96] + struct.pack("<f", 1e30) + binary_base[100:], "binary coordinate 1e30", "refuse"),
        (binary_base[:96] + struct.pack("<f", float("nan")) + binary_base[100:], "binary coordinate nan", "refuse"),
        (b"", "an empty file", "refuse"),
        (binary_base, "the binary mesh, intact", "accept"),
        (ascii_base.encode(), "the ASCII mesh, intact", "accept"),
    ]
    for data, what, expect in stl_fixed:
        cases.append(Case("stl", what, {"case.toml": stl_scenario.encode(), "tool.stl": data}, expect))
    for _ in range(n_stl - len(stl_fixed)):
        if rng.random() < 0.5:
            text, w = random_text_mutation(rng, ascii_base)
            data, w = text.encode("utf-8", "surrogateescape"), "ASCII: " + w
        else:
            data, w = random_bytes_mutation(rng, binary_base, keep=80)
            w = "binary: " + w
        cases.append(Case("stl", w, {"case.toml": stl_scenario.encode(), "tool.stl": data}))

    # Checkpoints: one written after 20 steps of the shrunk paper-compression, continued for a few steps.
    base_dir = os.path.join(work, "checkpoint_base")
    os.makedirs(base_dir, exist_ok=True)
    with open(os.path.join(base_dir, "case.toml"), "w") as fh:
        fh.write(compression)
    subprocess.run([exe, "run", "case.toml", "--out", "out", "--quiet", "--threads", "1", "--stop-after-steps", "20",
                    "--checkpoint-every", "20"], cwd=base_dir, check=True, capture_output=True, timeout=120)
    with open(os.path.join(base_dir, "out", "checkpoint.bin"), "rb") as fh:
        checkpoint = fh.read()
    ck_fixed = [
        (checkpoint[:len(checkpoint) // 2], "cut off in the payload", "refuse"),
        (checkpoint[:30], "cut off in the header", "refuse"),
        (b"", "an empty file", "refuse"),
        (checkpoint[:CHECKPOINT_HEADER] + checkpoint[CHECKPOINT_HEADER:][::-1], "the payload reversed, old checksum", "refuse"),
        (checkpoint, "the checkpoint, intact", "accept"),
    ]
    for off, what in ((12, "format version"), (16, "byte order mark"), (20, "dimension"), (24, "particle count"),
                      (32, "set-up fingerprint")):
        data = bytearray(checkpoint)
        data[off] ^= 0x01
        ck_fixed.append((bytes(data), f"header: {what} changed", "refuse"))
    for data, what, expect in ck_fixed:
        cases.append(Case("checkpoint", what, {"case.toml": compression.encode(), "checkpoint.bin": data}, expect,
                          restart="checkpoint.bin"))
    for k in range(n_checkpoint - len(ck_fixed)):
        data, w = random_bytes_mutation(rng, checkpoint, keep=CHECKPOINT_HEADER)
        if k % 2 == 0 and w.startswith("bit flipped"):  # the flip alone: the checksum no longer matches
            cases.append(Case("checkpoint", w + ", old checksum", {"case.toml": compression.encode(), "checkpoint.bin": data},
                              "refuse", restart="checkpoint.bin"))
        else:
            cases.append(Case("checkpoint", w + ", checksum made to match",
                              {"case.toml": compression.encode(), "checkpoint.bin": with_checksum(data)},
                              restart="checkpoint.bin"))
    return cases


# ------------------------------------------------------------------------------------------- running
def run_case(exe, work, index, case, timeout):
    folder = os.path.join(work, f"case_{index:04d}")
    os.makedirs(folder)
    for name, data in case.files.items():
        path = os.path.join(folder, name)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "wb") as fh:
            fh.write(data)
    argv = [exe, "run", "case.toml", "--out", "out", "--quiet", "--threads", "1", "--stop-after-steps", str(STEPS)]
    if case.restart:
        argv += ["--restart", case.restart]
    # One thread, and a wait policy given, so that rockdem does not start itself again to set one.
    env = dict(os.environ, OMP_NUM_THREADS="1", OMP_WAIT_POLICY="passive")
    start = time.monotonic()
    try:
        p = subprocess.run(argv, cwd=folder, capture_output=True, timeout=timeout, env=env)
    except subprocess.TimeoutExpired:
        return f"hang: no exit after {timeout} s"
    seconds = time.monotonic() - start
    rc, err = p.returncode, p.stderr.decode("utf-8", "replace")
    summary = os.path.exists(os.path.join(folder, "out", "summary.json"))
    failure = None
    if rc < 0:
        failure = f"crash: signal {-rc}"
    elif SANITIZER.search(err):
        failure = "sanitizer report"
    elif rc not in (0, 1, 2):
        failure = f"exit code {rc}"
    elif rc == 1 and (not err.startswith("run failed: ") or ESCAPED.search(err)):
        failure = "an exception escaped rockdem's checks"
    elif rc == 2 and not err.startswith("error: "):
        failure = "exit 2 without 'error: ' first"
    elif rc == 2 and summary:
        failure = "refused but wrote summary.json"
    elif case.expect == "refuse" and rc != 2:
        failure = f"should be refused (exit 2), got exit {rc}"
    elif case.expect == "accept" and rc != 0:
        failure = f"should run (exit 0), got exit {rc}"
    if failure:
        return f"{failure}\n    stderr: {err.strip()[:400]}"
    shutil.rmtree(folder, ignore_errors=True)
    return (rc, seconds)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rockdem", required=True)
    ap.add_argument("--examples", required=True)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--cases", type=int, default=1000)
    ap.add_argument("--timeout", type=float, default=20.0, help="seconds a case may take (a hang past it)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--keep", help="folder for the cases (kept); default: a temporary folder, removed")
    args = ap.parse_args()
    exe = os.path.abspath(args.rockdem)
    work = os.path.abspath(args.keep) if args.keep else tempfile.mkdtemp(prefix="rockdem_fuzz_")
    if os.path.exists(work) and args.keep:
        shutil.rmtree(work)
    os.makedirs(work, exist_ok=True)
    start = time.monotonic()
    cases = make_cases(exe, os.path.abspath(args.examples), args.seed, args.cases, work)
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        results = list(pool.map(lambda ic: run_case(exe, work, ic[0], ic[1], args.timeout), enumerate(cases)))
    failures = [(i, c, r) for i, (c, r) in enumerate(zip(cases, results)) if isinstance(r, str)]
    for i, c, r in failures:
        print(f"FAIL case {i:04d} [{c.family}] {c.what} (expect {c.expect}): {r}")
    by_family = {}
    for c, r in zip(cases, results):
        f = by_family.setdefault(c.family, {"cases": 0, "ran": 0, "refused": 0, "failed run": 0, "bad": 0})
        f["cases"] += 1
        if isinstance(r, str):
            f["bad"] += 1
        else:
            f[{0: "ran", 1: "failed run", 2: "refused"}[r[0]]] += 1
    for name, f in by_family.items():
        print(f"{name:>10}: " + ", ".join(f"{v} {k}" for k, v in f.items()))
    slowest = max((r[1] for r in results if not isinstance(r, str)), default=0.0)
    print(f"fuzz: seed {args.seed}, {len(cases)} cases, slowest {slowest:.1f} s, {time.monotonic() - start:.0f} s in all")
    if not args.keep and not failures:
        shutil.rmtree(work, ignore_errors=True)
    elif failures:
        print(f"the failing cases are in {work}")
    print(f"{len(cases) - len(failures)} passed, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
