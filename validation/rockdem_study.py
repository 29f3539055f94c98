"""Helpers shared by the validation scripts (calibrated_rocks.py, pick_formulas.py, rock_cutting.py).

- builtin_with_rock: a built-in scenario with its rock replaced by a material include;
- rock_header: the measured strengths (and friction angle) a calibrated rock's header states;
- run_rockdem: one `rockdem run` or `rockdem sweep`, one thread, its summary.json (or sweep.json) read back;
- stats, pm: mean, sample standard deviation and range over the seeds, and how a table prints them.
"""
import json, math, os, re, statistics, subprocess, sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROCKDEM = os.path.join(ROOT, "build", "rockdem")

# pick_formulas.py's and rock_cutting.py's reduced pick case: a smaller block (the built-in's is 50 x 30 x 30 mm)
# and a shorter cut (the built-in's is 20 mm).
PICK_REDUCED = ["specimen.size=[0.04,0.025,0.025]", "scenario.cut_length=0.012"]


def fail(message, status=2):
    """The validation scripts' error: 'error: ' on stderr, exit 2 for bad input (1 for a failed run)."""
    print(f"error: {message}", file=sys.stderr)
    sys.exit(status)


def check_rockdem(rockdem):
    if not (os.path.isfile(rockdem) and os.access(rockdem, os.X_OK)):
        fail(f"--rockdem: '{rockdem}' is not an executable file (build it: cmake --build build)")


def builtin_with_rock(rockdem, builtin, rock):
    """The built-in `builtin` (as `rockdem show` prints it) with its [[materials]] and [[interactions]] replaced by
    `include = [rock]`. The built-in's other tables (the specimen included) win over the include's."""
    text = subprocess.run([rockdem, "show", builtin], check=True, capture_output=True, text=True).stdout
    text = text[: text.index("[[materials]]")]
    return f'include = ["{os.path.abspath(rock)}"]\n' + text


def rock_header(rock):
    """The strengths a calibrated rock's header (its comment lines before the first table) states, in SI units:
    {"sigma_c", "sigma_t", "phi_deg", "line"}, each key only where the header gives it. The line
    '# Built-in lab tests ...' (the shipped rocks' measurement on the built-in lab tests) is preferred; otherwise
    the first line giving both 'sigma_c = X MPa' and 'sigma_t = Y MPa' (a '+- s' after X or Y allowed) that is not
    the calibration's targets, and the targets' line last. phi is the
    first 'phi = Z deg' of the header (the internal friction angle of a measured strength envelope)."""
    header = []
    for line in open(rock, encoding="utf-8"):
        if line.lstrip().startswith("["):
            break
        if line.startswith("#"):
            header.append(line.rstrip("\n"))
    number = r"([0-9][0-9.eE+-]*)(?:\s*\+-\s*[0-9.eE+-]+)?"
    found = {}
    rank = lambda l: 0 if l.startswith("# Built-in lab tests") else 2 if "target" in l.lower() else 1
    for i in sorted(range(len(header)), key=lambda i: rank(header[i])):
        line = header[i]
        c = re.search(rf"\bsigma_c\s*=\s*{number}\s*MPa", line)
        t = re.search(rf"\bsigma_t\s*=\s*{number}\s*MPa", line)
        if c and t:
            # A continuation line ('#   ...') is quoted with the line it continues.
            said = (header[i - 1].strip("# ") + " " if line.startswith("#  ") and i > 0 else "") + line.strip("# ")
            found.update(sigma_c=float(c.group(1)) * 1e6, sigma_t=float(t.group(1)) * 1e6, line=said)
            break
    for line in header:
        p = re.search(rf"\bphi\s*=\s*{number}\s*deg", line)
        if p:
            found["phi_deg"] = float(p.group(1))
            break
    return found


def run_rockdem(rockdem, args, out, reuse=False, about=""):
    """`rockdem ARGS --quiet --out OUT`, one OpenMP thread (OMP_NUM_THREADS=1 unless set); returns its summary.json
    (sweep.json for a sweep). With reuse, a run whose output is already in OUT is not run again. A failed run
    exits with rockdem's status 2 (bad input) or 1 and the tail of its messages, `about` after them."""
    done = os.path.join(out, "sweep.json" if args[0] == "sweep" else "summary.json")
    if not (reuse and os.path.exists(done)):
        env = dict(os.environ, OMP_NUM_THREADS=os.environ.get("OMP_NUM_THREADS", "1"))
        p = subprocess.run([rockdem] + args + ["--quiet", "--out", out], env=env, capture_output=True, text=True)
        if p.returncode != 0:
            fail(f"{' '.join(args)}: rockdem exited with status {p.returncode}:\n{p.stderr.strip()[-2000:]}{about}",
                 2 if p.returncode == 2 else 1)
    return json.load(open(done))


def stats(values):
    """(mean, sample standard deviation, min, max) of `values` (sd 0 for one value)."""
    m = statistics.fmean(values)
    sd = statistics.stdev(values) if len(values) > 1 else 0.0
    return m, sd, min(values), max(values)


def pm(s, scale=1.0, digits=3):
    """'mean ± sd (min-max)' of a stats() tuple, each multiplied by scale; '-' for NaN."""
    m, sd, lo, hi = (v * scale for v in s)
    if math.isnan(m):
        return "-"
    return f"{m:.{digits}g} ± {sd:.2g} ({lo:.{digits}g}-{hi:.{digits}g})"
