#!/usr/bin/env python3
"""CLI tests for aeroblade: the spec/cli.md contract (JSON keys, exit codes, files), run on the bundled examples,
and the bad-input catalogue (tests/input/invalid): every bad model exits 1 with a located message and prints no numbers.
Prints "N passed, N failed"."""
import argparse, glob, json, math, os, subprocess, sys

ap = argparse.ArgumentParser()
ap.add_argument("--cli"); ap.add_argument("--examples"); ap.add_argument("--tests"); ap.add_argument("--work")
A = ap.parse_args()
passed = failed = 0

def check(cond, what):
    global passed, failed
    if cond:
        passed += 1
    else:
        failed += 1
        print("FAIL", what)

def run(*args):
    p = subprocess.run([A.cli] + list(args), capture_output=True, text=True, timeout=300)
    return p.returncode, p.stdout, p.stderr

def rel(a, b):
    return abs(a - b) / abs(b)

ex = lambda n: os.path.join(A.examples, n)

# --- version and help -----------------------------------------------------------------------------
rc, out, err = run("--version")
check(rc == 0 and out.startswith("aeroblade "), "--version")
rc, out, err = run("--help")
check(rc == 0 and "modes" in out and "check" in out, "--help lists commands")
rc, out, err = run("modes", "--help")
check(rc == 0 and "--rpm" in out, "modes --help")
rc, out, err = run("frobnicate")
check(rc == 1 and "unknown command" in err, "unknown command exits 1")

# --- modes --json on the uniform beam: spec/cli.md keys; values against Wright 1982 (Bir 2009 Table 3a) ---
rc, out, err = run("modes", ex("uniform_beam.yaml"), "--json", "--modes", "8")
check(rc == 0, "modes uniform_beam exit 0 (stderr: %s)" % err.strip())
if rc == 0:
    j = json.loads(out)
    for k in ("command", "model", "element", "elements", "dofs", "rotor_speed", "stiffness_factor", "modes"):
        check(k in j, "modes JSON has key %s" % k)
    check(j["command"] == "modes", "command = modes")
    m = j["modes"]
    check(len(m) == 8, "8 modes returned")
    for k in ("n", "label", "type", "freq_hz", "omega", "per_rev", "damping_ratio", "energy"):
        check(all(k in x for x in m), "every mode has %s" % k)
    check(all(m[i]["omega"] <= m[i + 1]["omega"] for i in range(len(m) - 1)), "modes in increasing frequency")
    check(all(abs(x["freq_hz"] * 2 * math.pi - x["omega"]) <= 1e-9 * x["omega"] for x in m), "freq_hz = omega / 2 pi")
    check(all(abs(x["per_rev"] - x["omega"] / j["rotor_speed"]) <= 1e-9 * x["per_rev"] for x in m), "per_rev = omega / Omega")
    flap = [x for x in m if x["type"] == "flap"]
    # Wright et al. 1982 via Bir 2009 Table 3a at lambda = 6 (= Omega rad/s for this beam): 7.360, 26.809 (3 decimals printed)
    ref = {"1F": 7.360, "2F": 26.809}
    for x in flap:
        if x["label"] in ref:
            check(rel(x["omega"], ref[x["label"]]) < 1e-3, "%s %.4f vs Wright 1982 %.3f" % (x["label"], x["omega"], ref[x["label"]]))
    check([x["label"] for x in flap][:2] == ["1F", "2F"], "flap labels 1F, 2F in order")
    check(all(abs(sum(x["energy"].values()) - 1) < 1e-9 for x in m), "energy fractions sum to 1")

# --- modes: human table, --rpm override, --shapes CSV, --dump-matrices ------------------------------
os.makedirs(A.work, exist_ok=True)
shp = os.path.join(A.work, "bo105_shapes.csv")
dump = os.path.join(A.work, "bo105_mats")
for f in glob.glob(os.path.join(dump, "*.mtx")):
    os.remove(f)
rc, out, err = run("modes", ex("bo105.yaml"), "--shapes", shp, "--dump-matrices", dump)
check(rc == 0 and "1F" in out and "per rev" in out, "modes bo105 table (stderr: %s)" % err.strip())
check(os.path.exists(shp), "shapes CSV written")
if os.path.exists(shp):
    lines = [l for l in open(shp) if not l.startswith("#")]
    check(lines[0].strip() == "mode,label,freq_hz,r,u,v,w,phi,v_slope,w_slope", "shapes header")
for n in ("M.mtx", "Ke.mtx", "Komega.mtx", "G.mtx"):
    p = os.path.join(dump, n)
    check(os.path.exists(p) and open(p).readline().startswith("%%MatrixMarket matrix coordinate real"), "dump %s" % n)
if os.path.exists(os.path.join(dump, "M.mtx")):
    try:
        import numpy as np, scipy.io, scipy.sparse.linalg as sla
        M = scipy.io.mmread(os.path.join(dump, "M.mtx")).tocsc()
        K = (scipy.io.mmread(os.path.join(dump, "Ke.mtx")) + 44.4 ** 2 * scipy.io.mmread(os.path.join(dump, "Komega.mtx"))).tocsc()
        vals = np.sort(sla.eigsh(K, k=6, M=M, sigma=-1.0, which="LM")[0])
        rc2, out2, _ = run("modes", ex("bo105.yaml"), "--json", "--modes", "6")
        mine = [x["omega"] ** 2 for x in json.loads(out2)["modes"]]
        check(all(rel(a, b) < 1e-8 for a, b in zip(mine, vals)), "SciPy eigsh on the dumped matrices equals aeroblade (1e-8)")
    except ImportError:
        print("note: SciPy missing, eigsh cross-check skipped")
rc, out, err = run("modes", ex("bo105.yaml"), "--rpm", "0", "--json")
check(rc == 0 and all(x["per_rev"] is None for x in json.loads(out)["modes"]), "per_rev null at zero speed")

# --- check ---------------------------------------------------------------------------------------------
rc, out, err = run("check", ex("uniform_beam.yaml"), "--json")
check(rc == 0, "check exit 0 (%s)" % err.strip())
if rc == 0:
    j = json.loads(out)
    for k in ("command", "blade_mass", "first_moment", "flap_inertia", "lock_number", "solidity", "root_centrifugal_force", "warnings"):
        check(k in j, "check JSON has %s" % k)
    L, m, Om = 31.623, 100.0, 6.0
    check(rel(j["blade_mass"], m * L) < 1e-12, "blade mass = m L")
    check(rel(j["first_moment"], m * L * L / 2) < 1e-12, "first moment = m L^2 / 2")
    check(rel(j["flap_inertia"], m * L ** 3 / 3) < 1e-12, "flap inertia = m L^3 / 3")
    check(rel(j["root_centrifugal_force"], m * Om ** 2 * L ** 2 / 2) < 1e-12, "root CF = m Omega^2 L^2 / 2")

# --- usage errors: exit 1, message, no numbers on stdout ------------------------------------------------
for args, msg in [(("modes",), "missing MODEL"),
                  (("modes", ex("bo105.yaml"), "--rpm", "abc"), "--rpm expects a number"),
                  (("modes", ex("bo105.yaml"), "--rpm", "100", "--omega", "3"), "either --rpm or --omega"),
                  (("modes", ex("bo105.yaml"), "--element", "euler"), "euler"),
                  (("modes", ex("bo105.yaml"), "--modes", "0"), "--modes must be >= 1"),
                  (("modes", ex("bo105.yaml"), "--bogus"), "unknown option --bogus"),
                  (("modes", ex("bo105.yaml"), "--H", "-1"), "--H"),
                  (("modes", "/nonexistent/model.yaml"), "/nonexistent/model.yaml")]:
    rc, out, err = run(*args)
    check(rc == 1 and msg in err and out.strip() == "", "usage error %s -> exit 1 with '%s' (got %d: %s)" % (args[1:], msg, rc, err.strip()))

# --- trim --ct: an implausible thrust coefficient is refused before any work, with a hint (issue 18) -----------------
# CT = T / (rho pi R^2 (Omega R)^2) is 0.002-0.02 on real rotors; 6 (a percentage? CT/sigma?), 0 and negatives are not
hint = "a thrust coefficient is typically 0.002-0.02 (CT = T / (rho pi R^2 (Omega R)^2)); was a percentage or CT/sigma given?"
for ct in ("6", "0.6", "0.1000001", "0", "-0.006"):
    rc, out, err = run("trim", ex("ghm.yaml"), "--ct", ct)
    want = "aeroblade: error: --ct %s: %s" % (ct, hint)
    check(rc == 1 and err.strip() == want and out.strip() == "",
          "trim --ct %s -> exit 1 with the hint (got %d: %s)" % (ct, rc, err.strip()))
rc, out, err = run("trim", ex("ghm.yaml"), "--ct", "6", "--json")
check(rc == 1 and out.strip() == "", "trim --ct 6 --json: exit 1, no JSON (got %d)" % rc)
rc, out, err = run("trim", ex("ghm.yaml"), "--ct", "0.006", "--json")
check(rc == 0 and json.loads(out)["converged"] and abs(json.loads(out)["ct"] - 0.006) < 1e-6,
      "trim --ct 0.006 still trims (got %d: %s)" % (rc, err.strip()))

# --- --out DIR is created with its parents (mkdir -p) by every command that writes files into it (issue 18) ----------
import shutil
outroot = os.path.join(A.work, "out_created")
shutil.rmtree(outroot, ignore_errors=True)
airfoil = os.path.join(A.tests, "reference", "airfoils", "naca0012.c81")
bmi = os.path.join(A.tests, "reference", "bmodes", "Test01_nonunif_blade.bmi")
for name, args, written in [
        ("modes", ("modes", ex("uniform_beam.yaml"), "--modes", "4", "--shapes", "s.csv"), "s.csv"),
        ("modes-dump", ("modes", ex("uniform_beam.yaml"), "--modes", "4", "--dump-matrices", "mats"), "mats/M.mtx"),
        ("fan", ("fan", ex("uniform_beam.yaml"), "--rpm", "0:60:3", "--modes", "4", "--plot", "f.svg"), "f.svg"),
        ("hstudy", ("hstudy", ex("uniform_beam.yaml"), "--H", "1,2", "--modes", "4", "--plot", "h.svg"), "h.svg"),
        ("simulate", ("simulate", ex("ghm.yaml"), "--revs", "1", "--history", "h.csv"), "h.csv"),
        ("export", ("export", ex("ghm.yaml"), "--format", "json", "-o", "g.json"), "g.json"),
        ("polar", ("polar", airfoil, "--alpha", "0:10:3", "--mach", "0.3", "--plot", "p.svg"), "p.svg"),
        ("convert", ("convert", bmi), "Test01_nonunif_blade.yaml")]:
    d = os.path.join(outroot, name, "two", "levels")
    rc, out, err = run(*(args + ("--out", d)))
    check(rc == 0 and os.path.isfile(os.path.join(d, written)),
          "%s --out %s: directory created, %s written in it (exit %d: %s)" % (name, d, written, rc, err.strip()))
    # every command announces each file it writes on stderr (issue 18), unless --quiet
    check("wrote " + os.path.join(d, written) in err.splitlines(), "%s announces %s on stderr: %s" % (name, written, err))
    rc, out, err = run(*(args + ("--out", d, "--quiet")))
    check(rc == 0 and "wrote" not in err, "%s --quiet: no announcement (%s)" % (name, err.strip()))
rc, out, err = run("polar", airfoil, "--alpha", "3", "--mach", "0.3", "--out", os.path.join(outroot, "polar", "two"))
check(rc == 0 and "CL" in out, "--out on an existing directory is fine (exit %d: %s)" % (rc, err.strip()))
blocker = os.path.join(outroot, "a_file")
open(blocker, "w").close()
rc, out, err = run("polar", airfoil, "--alpha", "3", "--mach", "0.3", "--plot", "p.png", "--out", os.path.join(blocker, "x"))
check(rc == 1 and err.strip() == "aeroblade: error: --out: cannot create directory %s: Not a directory" % os.path.join(blocker, "x")
      and out == "", "--out under a file: exit 1 with the reason (got %d: %s)" % (rc, err.strip()))
rc, out, err = run("trim", ex("ghm.yaml"), "--ct", "0.006", "--out", os.path.join(outroot, "trim"))
check(rc == 0 and not os.path.exists(os.path.join(outroot, "trim")), "trim writes no file: its --out is not created")

# --- modes --plot (issue 18): every curve peaks at exactly 1, every mode its own colour+dash in every panel, the legend
# carries the frequency, torsion smooth (no kinks at the nodes). The picture's gnuplot script is kept through
# AEROBLADE_PLOT_SCRIPT and its datablocks read back.
import re
def plot_script(args, png):
    script = os.path.join(A.work, os.path.basename(png) + ".gp")
    for f in (png, script):
        if os.path.exists(f):
            os.remove(f)
    p = subprocess.run([A.cli] + list(args) + ["--plot", png], capture_output=True, text=True, timeout=300,
                       env=dict(os.environ, AEROBLADE_PLOT_SCRIPT=script))
    txt = open(script).read() if os.path.exists(script) else ""
    blocks = {m.group(1): [tuple(map(float, l.split())) for l in m.group(2).strip().splitlines()]
              for m in re.finditer(r"^\$(p\d+d\d+) << EOD\n(.*?)^EOD", txt, re.S | re.M)}
    looks = re.findall(r"\$(p\d+d\d+) using 1:2 with lines lw 2 dt (\d+) lc (\d+) title \"([^\"]*)\"", txt)
    return p, blocks, looks
for model in ("bo105.yaml", "nrel5mw.yaml"):
    png = os.path.join(A.work, "shapes_" + model.replace(".yaml", ".png"))
    p, blocks, looks = plot_script(("modes", ex(model), "--modes", "10", "--json"), png)
    check(p.returncode == 0 and os.path.isfile(png) and os.path.getsize(png) > 30000,
          "modes %s --plot: a PNG of plausible size (exit %d, %d bytes)" % (model, p.returncode,
                                                                          os.path.getsize(png) if os.path.isfile(png) else 0))
    if p.returncode != 0:
        continue
    modes = json.loads(p.stdout)["modes"]
    peaks = [max(abs(y) for _, y in d) for d in blocks.values()]
    check(len(blocks) >= 10 and all(pk == 1 for pk in peaks),
          "%s: every plotted curve peaks at magnitude 1 (%d curves, peaks %g..%g)" % (model, len(blocks), min(peaks), max(peaks)))
    dom = [max(y for _, y in blocks[k]) for k, _, _, t in looks if "(" not in t]  # a mode's own component: +1
    check(len(dom) == 10 and all(pk == 1 for pk in dom), "%s: each mode's dominant component peaks at +1" % model)
    look = {}
    for _, dt, lc, title in looks:
        look.setdefault(title.split()[0], set()).add((dt, lc))
    check(len(look) == 10 and all(len(v) == 1 for v in look.values()) and len({next(iter(v)) for v in look.values()}) == 10,
          "%s: 10 modes, each one colour+dash in all panels, all distinct: %s" % (model, look))
    legend_ok = all(re.match(r"%s %s Hz( \(|$)" % (m["label"], re.escape(("%#.3g" % m["freq_hz"]).rstrip("."))), t)
                    for m in modes for _, _, _, t in looks if t.split()[0] == m["label"])
    check(legend_ok, "%s: legends name label and frequency (%s)" % (model, [t for _, _, _, t in looks][:4]))
    # torsion panel (p2): the largest slope jump between sample intervals, against the same curve taken linear between
    # the nodes (what the elements' C0 phi draws): a kink at every node gave a ratio 1 (BO-105 3T: 0.197), now 0.03/0.197
    ne = json.loads(p.stdout)["elements"]
    step = (400 // ne if ne < 400 else 1) + 1  # the samples: every node and 400 / elements points inside each element
    for k, d in blocks.items():
        if not k.startswith("p2"):
            continue
        sl = lambda q: [(q[i + 1][1] - q[i][1]) / (q[i + 1][0] - q[i][0]) for i in range(len(q) - 1)]
        jump = lambda s: max(abs(s[i + 1] - s[i]) for i in range(len(s) - 1)) / max(map(abs, s))
        j_new, j_lin = jump(sl(d)), jump(sl(d[::step]))
        check(j_new < 0.3 * j_lin, "%s torsion %s smooth: slope jump %.3g vs %.3g linear between nodes" % (model, k, j_new, j_lin))
    os.remove(png)

# --- modes --shapes of complex (gyroscopic) modes (issue 18): real columns keep their names, _im columns follow. The
# Coriolis force of a lag velocity is axial and in quadrature: the 1L shape's axial motion is all imaginary (it was
# lost when only real parts were written); the undamped, non-gyroscopic solve keeps the real-only columns
import csv as _csv
def read_shapes(f):
    rows = list(_csv.reader(l for l in open(f) if not l.startswith("#")))
    return rows[0], [dict(zip(rows[0], r)) for r in rows[1:]]
cs, rs = os.path.join(A.work, "cshapes.csv"), os.path.join(A.work, "rshapes.csv")
rc, out, err = run("modes", ex("bo105.yaml"), "--coriolis", "--modes", "4", "--shapes", cs, "--quiet")
rc2, out2, err2 = run("modes", ex("bo105.yaml"), "--modes", "4", "--shapes", rs, "--quiet")
check(rc == 0 and rc2 == 0, "modes --shapes, with and without --coriolis")
if rc == 0 and rc2 == 0:
    real_cols = "mode,label,freq_hz,r,u,v,w,phi,v_slope,w_slope".split(",")
    hc, rows = read_shapes(cs)
    hr, _ = read_shapes(rs)
    check(hr == real_cols, "real modes: the real columns only (%s)" % hr)
    check(hc == real_cols + [c + "_im" for c in real_cols[4:]], "complex modes: real columns, then _im columns (%s)" % hc)
    tip = [r for r in rows if r["label"] == "1L"][-1]
    u, ui, v = float(tip["u"]), float(tip["u_im"]), float(tip["v"])
    check(abs(ui) > 1e-3 * abs(v) and abs(u) < 1e-6 * abs(ui),
          "1L with Coriolis: tip axial motion in quadrature (u %.3g, u_im %.3g, v %.3g)" % (u, ui, v))
    for f in (cs, rs):
        os.remove(f)

# --- --dump-matrices writes dofs.csv, the DOF map of the .mtx rows (issue 18): one row per matrix row, in order; and the
# map is right: the rigid flap rotation about the hinge of the articulated blade built from it (w = r - e at the w rows,
# w' = 1 at the w' rows) has x^T M x = the flap inertia about the hinge from `check` (integral m (r - e)^2 dr), plus the
# sections' rotary inertia integral I_flap dr, 5e-5 of it here: tolerance 1e-4 (a wrong radius or name is off by far more)
def read_mtx(f):
    lines = [l for l in open(f) if not l.startswith("%")]
    n, m, nnz = map(int, lines[0].split())
    sym = "symmetric" in open(f).readline()
    return n, m, sym, [(int(a), int(b), float(v)) for a, b, v in (l.split() for l in lines[1:])]
rc, out, err = run("check", ex("articulated.yaml"), "--json")
ib, e_hinge = (json.loads(out)["flap_inertia"], json.loads(out)["root_offset"]) if rc == 0 else (None, None)
for element in ("timoshenko", "flt"):
    dd = os.path.join(A.work, "dump_" + element)
    rc, out, err = run("modes", ex("articulated.yaml"), "--element", element, "--modes", "2", "--dump-matrices", dd)
    check(rc == 0 and "wrote " + os.path.join(dd, "dofs.csv") in err.splitlines(), "%s: dofs.csv written and announced" % element)
    if rc != 0:
        continue
    dofs = list(_csv.DictReader(l for l in open(os.path.join(dd, "dofs.csv")) if not l.startswith("#")))
    n, m, sym, ent = read_mtx(os.path.join(dd, "M.mtx"))
    check(n == m == len(dofs) and [int(d["row"]) for d in dofs] == list(range(1, n + 1)),
          "%s: dofs.csv has one row per matrix row, 1..%d (%d rows)" % (element, n, len(dofs)))
    check(all(d["dof"] in ("u", "v", "w", "phi", "v'", "w'") for d in dofs) and
          all((d["node"] == "") != (d["element"] == "") for d in dofs), "%s: DOF names and node/element columns" % element)
    check(sorted(d["dof"] for d in dofs if d["node"] == "1") == ["phi", "v'", "w'"],
          "%s: the hinge node keeps phi (pitch spring), v', w'" % element)
    x = {int(d["row"]): (float(d["r"]) - e_hinge if d["dof"] == "w" else 1.0) for d in dofs if d["dof"] in ("w", "w'")}
    q = sum(x.get(i, 0) * v * x.get(j, 0) * (2 if sym and i != j else 1) for i, j, v in ent)
    check(ib is not None and rel(q, ib) < 1e-4, "%s: rigid flap x^T M x %.6g vs flap inertia %.6g" % (element, q, ib))
    check(element != "flt" or sum(d["node"] == "" for d in dofs) == 3 * json.loads(
          run("modes", ex("articulated.yaml"), "--element", "flt", "--json", "--modes", "1")[1])["elements"],
          "flt: three internal DOFs per element")
    shutil.rmtree(dd)

# --- every command's --json carries its provenance (issue 18): "version" (= --version), "model_sha256" (SHA-256 of the
# input file's bytes), "arguments" (the command line after the command name, every option as given), and for the
# commands on a model the factors that shaped it (with --H-flap / --mass-factor given, they show)
import hashlib
version = run("--version")[1].split()[1]
prov_dir = os.path.join(A.work, "prov")
for name, args in [
        ("modes", ("modes", ex("uniform_beam.yaml"), "--modes", "2", "--rpm", "30")),
        ("check", ("check", ex("bo105.yaml"))),
        ("fan", ("fan", ex("uniform_beam.yaml"), "--rpm", "0:60:3", "--modes", "2")),
        ("hstudy", ("hstudy", ex("uniform_beam.yaml"), "--H", "1,2", "--modes", "2", "--H-flap", "2", "--mass-factor", "1.1")),
        ("simulate", ("simulate", ex("ghm.yaml"), "--revs", "1")),
        ("trim", ("trim", ex("ghm.yaml"), "--ct", "0.006")),
        ("inflow", ("inflow", ex("ghm.yaml"), "--ct", "0.006")),
        ("export", ("export", ex("ghm.yaml"), "--format", "json", "-o", "g.json", "--out", prov_dir)),
        ("polar", ("polar", airfoil, "--alpha", "3", "--mach", "0.3")),
        ("convert", ("convert", bmi, "-o", prov_dir))]:
    rc, out, err = run(*(args + ("--json", "--quiet")))
    j = json.loads(out) if rc == 0 else {}
    sha = hashlib.sha256(open(args[1], "rb").read()).hexdigest()
    check(rc == 0 and j.get("version") == version and j.get("model_sha256") == sha and
          j.get("arguments") == list(args[1:]) + ["--json", "--quiet"],
          "%s --json provenance: version %s, model_sha256 %s, arguments %s (exit %d: %s)"
          % (name, j.get("version"), j.get("model_sha256"), j.get("arguments"), rc, err.strip()))
    if name not in ("polar", "convert"):
        want = {"flap": 2, "lag": 1, "torsion": 1, "axial": 1, "mass": 1.1, "damping": 1} if name == "hstudy" else \
               {"flap": 1, "lag": 1, "torsion": 1, "axial": 1, "mass": 1, "damping": 1}
        check(j.get("factors") == want and "stiffness_factor" in j, "%s --json factors %s" % (name, j.get("factors")))
    if name == "check":  # bo105.yaml reads its section table from bo105_sections.csv: that file's hash too
        csvf = ex("bo105_sections.csv")
        check(j.get("sections_sha256") == hashlib.sha256(open(csvf, "rb").read()).hexdigest() and
              os.path.samefile(j.get("sections_file"), csvf), "check --json: sections_file and sections_sha256 (%s)"
              % j.get("sections_sha256"))
shutil.rmtree(prov_dir, ignore_errors=True)

# --- a .bmi's modepr (number of modes BModes prints) is the default number of modes (issue 18): Test01 says 20, the
# NREL 5-MW blade 12; --modes still wins; a YAML model without a reduction block keeps the default 10
for f, want in (("Test01_nonunif_blade.bmi", 20), ("nrel5mw_blade.bmi", 12)):
    path = os.path.join(A.tests, "reference", "bmodes", f)
    line = [l for l in open(path) if "modepr" in l][0]
    rc, out, err = run("modes", path, "--json")
    check(rc == 0 and int(line.split()[0]) == want and len(json.loads(out)["modes"]) == want,
          "modes %s: modepr %s -> %s modes" % (f, line.split()[0], len(json.loads(out)["modes"]) if rc == 0 else err))
rc, out, err = run("modes", bmi, "--modes", "3", "--json")
check(rc == 0 and len(json.loads(out)["modes"]) == 3, "--modes 3 overrides modepr")
rc, out, err = run("modes", ex("uniform_beam.yaml"), "--json")
check(rc == 0 and len(json.loads(out)["modes"]) == 10, "YAML model: default 10 modes")
rc, out, err = run("fan", bmi, "--rpm", "0:60:3", "--json")
check(rc == 0 and len(json.loads(out)["branches"]) == 20, "fan on a .bmi: modepr branches")

# --- bad-input catalogue: every case exits 1 with exactly its located messages and no numbers -------------------
# tests/input/invalid/NN_what.yaml + NN_what.expect (one expected message per line, as the user sees them; an optional first
# line "# status AB_E_..." names the library status, all of them input-class: exit 1). Run from the catalogue directory, as
# the catalogue's own library-level runner does, so the locations read as in the .expect files.
cat = os.path.join(A.tests, "input", "invalid")
cases = sorted(glob.glob(os.path.join(cat, "*.yaml")))
check(len(cases) >= 25, "catalogue has >= 25 cases (%d)" % len(cases))
for y in cases:
    exp = os.path.splitext(y)[0] + ".expect"
    if not os.path.exists(exp):
        continue
    want = [l.rstrip("\n") for l in open(exp) if l.strip() and not l.startswith("# ")]
    p = subprocess.run([A.cli, "check", os.path.basename(y)], capture_output=True, text=True, timeout=60, cwd=cat)
    got = [l for l in p.stderr.splitlines() if ": error: " in l]
    name = os.path.basename(y)
    check(p.returncode == 1 and p.stdout.strip() == "", "%s: exit 1 and no output (rc %d)" % (name, p.returncode))
    check(got == want, "%s: messages\n  got:      %s\n  expected: %s" % (name, got, want))

# --- static instability (issue 15): negative omega^2 of K(Omega) = H Ke + Omega^2 Komega are a divergence, not modes.
# BO-105's first axial mode (1327 rad/s at rest) is softened by -m Omega^2 u^2: K loses positive definiteness at
# 1327.93 rad/s = 12680.8 rpm (the fan's bisection); modes at 12680 rpm still has 1A at 14.96 rad/s, at 12682 rpm not.
rc, out, err = run("modes", ex("bo105.yaml"), "--rpm", "1e9")
check(rc == 2 and out == "" and err == "aeroblade: error: static instability (divergence) at rotor speed 1.0472e+08 rad/s "
      "(1e+09 rpm), H = 1: K = H Ke + Omega^2 Komega is not positive definite, 7 negative eigenvalues among the 7 modes "
      "computed: mode 1 (1A, axial) omega^2 = -1.09662e+16 rad^2/s^2; mode 2 (2A, axial) omega^2 = -1.09662e+16 "
      "rad^2/s^2; mode 3 (3A, axial) omega^2 = -1.09662e+16 rad^2/s^2; ...; spin softening exceeds the stiffness there, "
      "so these are not vibration modes: lower the rotor speed (rpm or rad/s?)\n",
      "modes --rpm 1e9: divergence, exit 2, no table (rc %d, stderr %s)" % (rc, err.strip()))
rc, out, err = run("modes", ex("bo105.yaml"), "--rpm", "1e9", "--json")
check(rc == 2 and out == "" and "static instability (divergence)" in err, "modes --rpm 1e9 --json: exit 2, no JSON")
rc, out, err = run("modes", ex("bo105.yaml"), "--rpm", "1e9", "--coriolis", "--modes", "3")
check(rc == 2 and out == "" and err == "aeroblade: error: static instability (divergence) at rotor speed 1.0472e+08 rad/s "
      "(1e+09 rpm), H = 1: K = H Ke + Omega^2 Komega is not positive definite, 3 negative eigenvalues among the 3 modes "
      "computed: mode 1 (1A, axial) omega^2 = -1.09662e+16 rad^2/s^2; mode 2 (2A, axial) omega^2 = -1.09662e+16 "
      "rad^2/s^2; mode 3 (3A, axial) omega^2 = -1.09662e+16 rad^2/s^2; spin softening exceeds the stiffness there, so "
      "these are not vibration modes: lower the rotor speed (rpm or rad/s?)\n",
      "modes --coriolis --rpm 1e9: the same divergence, not roots with damping -1 (stderr %s)" % err.strip())
rc, out, err = run("modes", ex("bo105.yaml"), "--rpm", "12682", "--modes", "2")
check(rc == 2 and out == "" and "1 negative eigenvalue among the 2 modes computed: mode 1 (1A, axial) omega^2 = -332.49 rad^2/s^2;" in err,
      "modes just past the onset: exit 2 (stderr %s)" % err.strip())
rc, out, err = run("modes", ex("bo105.yaml"), "--rpm", "12680", "--modes", "1", "--json")
check(rc == 0 and abs(json.loads(out)["modes"][0]["omega"] - 14.9586) < 1e-3 if rc == 0 else False,
      "modes just below the onset: 1A at 14.96 rad/s")
rc, out, err = run("fan", ex("bo105.yaml"), "--rpm", "0:20000:3")
check(rc == 2 and out == "" and err == "aeroblade: error: static instability (divergence) from 1327.93 rad/s (12680.8 rpm), "
      "H = 1: there the lowest eigenvalue of K = H Ke + Omega^2 Komega crosses zero (at the sweep's points 10000 and "
      "20000 rpm: omega^2 = 17534.4 and -2.62309e+06 rad^2/s^2, type axial), K is no longer positive definite (spin "
      "softening exceeds the stiffness) and there are no vibration modes beyond; end the sweep below that speed\n",
      "fan through the divergence: onset 12680.8 rpm, exit 2 (rc %d, stderr %s)" % (rc, err.strip()))
rc, out, err = run("hstudy", ex("bo105.yaml"), "--H", "1,0.9,0.8", "--rpm", "12000")
# 1A at H = 0.9: omega^2 = 7923 rad^2/s^2, falling by ~1.76e6 per unit H (its stiffness at rest): zero at H ~ 0.8955
check(rc == 2 and out == "" and err == "aeroblade: error: static instability (divergence) below H = 0.895507 at rotor speed "
      "1256.64 rad/s (12000 rpm): there the lowest eigenvalue of K = H Ke + Omega^2 Komega crosses zero (at the sweep's "
      "points H = 0.9 and 0.8: omega^2 = 7923.36 and -168417 rad^2/s^2, type axial), K is no longer positive definite "
      "and there are no vibration modes beyond; keep H above that value\n",
      "hstudy through the divergence: onset H = 0.8955, exit 2 (stderr %s)" % err.strip())
rc, out, err = run("fan", ex("bo105.yaml"), "--rpm", "0:12000:5", "--json")
check(rc == 0, "fan below the onset still exit 0 (stderr %s)" % err.strip())

# --- --modes beyond the DOFs refused (issue 15), modes beyond what the mesh resolves flagged ------------------
msg240 = ("aeroblade: error: --modes %d is more than the model has: 240 free DOFs (40 timoshenko elements, after the root "
          "constraints) give at most 240 modes; give --modes 240 or less, or refine the mesh (--elements)\n")
rc, out, err = run("modes", ex("bo105.yaml"), "--modes", "500")
check(rc == 1 and out == "" and err == msg240 % 500, "modes --modes 500 on 240 DOFs: exit 1 (rc %d, stderr %s)" % (rc, err.strip()))
rc, out, err = run("fan", ex("bo105.yaml"), "--rpm", "0:400:3", "--modes", "241")
check(rc == 1 and out == "" and err == msg240 % 241, "fan --modes 241: exit 1 (stderr %s)" % err.strip())
rc, out, err = run("modes", ex("bo105.yaml"), "--modes", "240", "--json")
check(rc == 0 and len(json.loads(out)["modes"]) == 240 if rc == 0 else False, "modes --modes 240 (= the DOFs) accepted")
# rule (cli/struct_common.h): resolved up to order n/2 in bending, n/6 in the Timoshenko element's torsion and axial
rc, out, err = run("modes", ex("bo105.yaml"), "--modes", "30", "--json")
if rc == 0:
    ms = json.loads(out)["modes"]
    check(all(isinstance(m["resolved"], bool) for m in ms), "every mode has resolved")
    check([m["label"] for m in ms if not m["resolved"]] == ["7T", "8T", "9T", "10T", "11T", "12T", "13T"],
          "30 BO-105 modes on 40 elements: 7T..13T unresolved (%s)" % [m["label"] for m in ms if not m["resolved"]])
check(err == "examples/bo105.yaml:35:3: warning: 7 modes beyond what the mesh resolves (7T, 8T, 9T, 10T, 11T, 12T, 13T): "
      "on 40 timoshenko elements a mode is resolved up to order 20 in flap and lag, 6 in torsion and axial (frequency "
      "error below about 0.4 %; 1 % at about 1.3 times that order); refine the mesh (--elements) for them\n".replace(
          "examples/bo105.yaml", ex("bo105.yaml")), "unresolved-mode warning with the mesh's location (stderr %s)" % err.strip())
rc, out, err = run("fan", ex("bo105.yaml"), "--rpm", "0:400:3", "--modes", "30", "--json")
if rc == 0:
    j = json.loads(out)
    check([b["label"] for b in j["branches"] if not b["resolved"]] == ["7T", "8T", "9T", "10T", "11T", "12T", "13T"],
          "fan branches: 7T..13T unresolved on 40 elements")
    check(all([m["resolved"] for m in p["modes"]].count(False) == 7 for p in j["points"]), "fan points: 7 unresolved modes each")
check(rc == 0 and "warning: 7 modes beyond what the mesh resolves (7T, 8T, 9T, 10T, 11T, 12T, 13T)" in err,
      "fan: the unresolved-mode warning (stderr %s)" % err.strip())
rc, out, err = run("modes", ex("bo105.yaml"), "--modes", "30", "--elements", "80")
check(rc == 0 and err == "", "30 modes on 80 elements: all resolved, no warning (stderr %s)" % err.strip())
rc, out, err = run("modes", ex("bo105.yaml"), "--modes", "30", "--element", "flt", "--json")
check(rc == 0 and all(m["resolved"] for m in json.loads(out)["modes"]) and err == "" if rc == 0 else False,
      "flt (quadratic torsion): 30 modes on 40 elements resolved (stderr %s)" % err.strip())

# --- plausibility warnings (issue 15): tip Mach, unit slips of the rotor speed, Lock number ----------------------
import shutil
for f in ("bo105_sections.csv", "naca0012.c81"):
    shutil.copy(ex(f), os.path.join(A.work, f))
bo_text = open(ex("bo105.yaml")).read()
def bo_variant(name, old, new):
    assert old in bo_text
    p = os.path.join(A.work, name)
    open(p, "w").write(bo_text.replace(old, new))
    return p
p424 = bo_variant("bo105_speed424.yaml", "  speed: 44.4", "  speed: 424")
w424 = ("%s:29:10: warning: rotor speed 424 [rad/s] gives a tip speed Omega R = 2083 m/s, tip Mach number 6.12 at sound "
        "speed 340.3 m/s (supersonic tips): did you mean speed_rpm: 424 (rpm; tip speed 218.1 m/s, Mach 0.641)?" % p424)
rc, out, err = run("check", p424)
check(rc == 0 and err == w424 + "\n", "check: speed 424 rad/s on a 4.912 m rotor names speed_rpm (stderr %s)" % err.strip())
rc, out, err = run("check", p424, "--json")
check(rc == 0 and json.loads(out)["warnings"] == [w424.split(": warning: ", 1)[1]] if rc == 0 else False,
      "check --json lists the speed warning under warnings")
rc, out, err = run("modes", p424, "--modes", "2", "--json")
check(w424 in err, "modes on the same model prints the warning too (stderr %s)" % err.strip())
prpm = bo_variant("bo105_rpm44.yaml", "  speed: 44.4", "  speed_rpm: 44.4")
rc, out, err = run("check", prpm)
check(rc == 0 and err == "%s:29:14: warning: rotor speed_rpm 44.4 [rpm] gives a tip speed Omega R = 22.84 m/s, tip Mach "
      "number 0.0671, unusually slow: did you mean speed: 44.4 (rad/s; tip speed 218.1 m/s, Mach 0.641)?\n" % prpm,
      "check: speed_rpm 44.4 names speed (stderr %s)" % err.strip())
prho = bo_variant("bo105_rho.yaml", "  density: 1.225", "  density: 12.25")
rc, out, err = run("check", prho)
check(rc == 0 and err == "%s:39:1: warning: Lock number gamma = rho a c R^4 / I_beta = 50.8 is outside the usual 1-20 "
      "(density 12.25 kg/m^3, lift slope 6.045 1/rad, chord 0.27 m, R = 4.912 m, flap inertia 229.1 kg m^2): check the "
      "section table's mass [kg/m] and chord [m] units and operating.density\n" % prho,
      "check: Lock number 50.8 flagged (stderr %s)" % err.strip())
rc, out, err = run("check", ex("bo105.yaml"))
check(rc == 0 and err == "", "check bo105 (tip Mach 0.641, Lock 5.08): no warning (stderr %s)" % err.strip())

print("%d passed, %d failed" % (passed, failed))
sys.exit(0 if failed == 0 and passed > 0 else 1)
