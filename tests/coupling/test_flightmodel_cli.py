#!/usr/bin/python3
"""The flight-model commands end to end (docs/cli.md): `linearize -o` writes the linear model whose steady-state
gain D - C A^-1 B reproduces the derivatives the same run prints (within 1 %, issue 14's acceptance, computed here
by plain Gaussian elimination on the file's matrices); `export --linear` carries the same model as lti_* items;
`simulate` with a free rotor speed reports rotor_speed_final and takes the flight condition by airspeed; bad
combinations are refused with exit 1 and no numbers.
SPDX-License-Identifier: GPL-2.0-or-later"""
import argparse, json, os, subprocess, sys

ap = argparse.ArgumentParser()
ap.add_argument("--cli", required=True)
ap.add_argument("--examples", required=True)
ap.add_argument("--work", required=True)
args = ap.parse_args()
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from ab_check import check, finish
os.makedirs(args.work, exist_ok=True)
os.chdir(args.work)
GHM = os.path.join(args.examples, "ghm.yaml")


def run(*a):
    return subprocess.run([args.cli, *a], capture_output=True, text=True, timeout=600)


def solve(A, B):
    """X = A^-1 B by Gaussian elimination with partial pivoting (A n x n, B n x m, lists of rows)."""
    n, m = len(A), len(B[0])
    M = [list(A[i]) + list(B[i]) for i in range(n)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(M[r][c]))
        M[c], M[p] = M[p], M[c]
        for r in range(c + 1, n):
            f = M[r][c] / M[c][c]
            if f:
                M[r] = [x - f * y for x, y in zip(M[r], M[c])]
    X = [[0.0] * m for _ in range(n)]
    for r in range(n - 1, -1, -1):
        for j in range(m):
            s = M[r][n + j] - sum(M[r][k] * X[k][j] for k in range(r + 1, n))
            X[r][j] = s / M[r][r]
    return X


# linearize -o: the file and the derivatives of the same run
r = run("linearize", GHM, "-o", "lin.json", "--json")
check(r.returncode == 0, "linearize -o lin.json: %s" % r.stderr[-300:])
if r.returncode == 0:
    j = json.loads(r.stdout)
    L = json.load(open("lin.json"))
    nx = len(L["A"])
    check(j["file"].endswith("lin.json") and j["states"] == nx and j["time_averaged"] is False,
          "JSON: file, states %d, exact (hover)" % nx)
    check(len(L["A"][0]) == nx and len(L["B"]) == nx and len(L["B"][0]) == 9 and len(L["C"]) == 10
          and len(L["C"][0]) == nx and len(L["D"]) == 10 and len(L["D"][0]) == 9 and len(L["state_names"]) == nx,
          "matrix sizes A %dx%d, B %dx9, C 10x%d, D 10x9 and the names" % (nx, nx, nx, nx))
    check(L["input_names"] == ["u", "v", "w", "p", "q", "r", "theta_0", "theta_1c", "theta_1s"]
          and L["output_names"] == ["X", "Y", "Z", "L", "M", "N", "Q", "beta_0", "beta_1c", "beta_1s"],
          "input and output names")
    X = solve(L["A"], L["B"])
    G = [[L["D"][k][i] - sum(L["C"][k][s] * X[s][i] for s in range(nx)) for i in range(9)] for k in range(10)]
    d = j["derivatives"]
    worst = 0.0
    for k, out in enumerate(d["outputs"]):
        big = max(abs(x) for x in d["values"][k][:9])
        for i in range(9):
            v = d["values"][k][i]
            if abs(v) >= 1e-3 * big:
                worst = max(worst, abs(G[k][i] - v) / abs(v))
    check(worst <= 0.01, "D - C A^-1 B from the file = the printed derivatives within 1 %% (%.3f %%)" % (100 * worst))
    # the tip-path plane: beta_0 of the operating point equals trim's beta_0 (deg in the JSON, rad in the file)
    check(abs(L["y0"][7] * 180 / 3.141592653589793 - j["trim"]["beta_0"]) <= 1e-3 * abs(j["trim"]["beta_0"]),
          "y0 beta_0 %.6f rad vs trim's %.6f deg" % (L["y0"][7], j["trim"]["beta_0"]))

# the inflow reported both ways (trim --json): lambda_m, the mass-flow inflow, is momentum theory's sqrt(CT/2) in hover;
# Peters-HaQuang's disk average lambda_mean equals it, Peters-He's truncated field averages to another value that
# converges to it with the harmonics (docs/theory.md)
import re as _re
body_src = open(os.path.join(args.examples, "ghm_body.yaml")).read()
body_src = _re.sub(r"(ghm_sections\.csv|ghm_airfoil\.c81)", lambda mm: os.path.join(args.examples, mm.group(1)), body_src)
open("ghm_body_abs.yaml", "w").write(body_src)
for name, path in (("Peters-HaQuang", GHM), ("Peters-He", "ghm_body_abs.yaml")):
    r = run("trim", path, "--ct", "0.0065", "--json")
    check(r.returncode == 0, "trim %s: %s" % (name, r.stderr[-200:]))
    if r.returncode == 0:
        t = json.loads(r.stdout)
        lm, lmean, ct = t["inflow"]["lambda_m"], t["inflow"]["lambda_mean"], t["ct"]
        mom = (ct / 2) ** 0.5
        print("%s: lambda_m %.8f, lambda_mean %.8f, sqrt(CT/2) %.8f" % (name, lm, lmean, mom))
        check(abs(lm / mom - 1) <= 1e-5, "%s: lambda_m = sqrt(CT/2) in hover (%.3g)" % (name, lm / mom - 1))
        if name == "Peters-HaQuang":
            check(abs(lmean / lm - 1) <= 1e-12, "Peters-HaQuang: lambda_mean = lambda_m")
        else:
            check(abs(lmean / lm - 1) > 1e-4, "Peters-He 4 harmonics: the field's average differs from lambda_m (%.3g)"
                  % (lmean / lm - 1))

# export --linear
r = run("export", GHM, "--linear", "-o", "ghm_lin.json", "--json")
check(r.returncode == 0, "export --linear: %s" % r.stderr[-300:])
if r.returncode == 0:
    e = json.load(open("ghm_lin.json"))
    check(all(k in e for k in ("lti_A", "lti_B", "lti_C", "lti_D", "lti_y0", "lti_state_names", "lti_info", "M", "ss_A")),
          "the export holds the blade and the lti_* items")
    check(json.loads(r.stdout)["linear_states"] == len(e["lti_A"]), "linear_states in the JSON")

# simulate with a free rotor speed, flight condition by airspeed
model = """name: free rotor speed
rotor: {blades: 4, radius: 5.0, speed: 40.0, inertia: 40.0, speed_dof: free}
blade:
  root: {type: clamped, offset: 0.3}
  elements: 10
  sections:
    columns: [r, mass, EI_flap, EI_lag, GJ, EA, chord, I_flap, I_lag]
    rows: [[0.3, 10.0, 2.0e5, 2.0e6, 5.0e4, 1.0e9, 0.3, 0.002, 0.02],
           [5.0, 10.0, 2.0e5, 2.0e6, 5.0e4, 1.0e9, 0.3, 0.002, 0.02]]
aero:
  stations: 30
  linear: {cl_alpha: 5.7, cl0: 0.0, cd0: 0.01}
  inflow: {model: uniform}
structure: {damping: {model: modal, ratio: 0.02}}
operating: {density: 1.225, sound_speed: 1e6, collective: 3.0}
simulation: {dpsi: 3.0}
"""
open("free.yaml", "w").write(model)
r = run("simulate", "free.yaml", "--airspeed", "40", "--alpha-disk", "8", "--rpm", "360", "--revs", "20",
        "--history", "free.csv", "--json")
check(r.returncode == 0, "simulate a free rotor: %s" % r.stderr[-300:])
if r.returncode == 0:
    s = json.loads(r.stdout)
    check(s["speed_dof"] == "free" and s["integrator"] == "etdrk4", "free speed, ETDRK4")
    w0 = 360 * 2 * 3.141592653589793 / 60
    check(s["rotor_speed_final"] > w0, "the rotor speeds up from 360 rpm in autorotative flow (%.4f > %.4f rad/s)"
          % (s["rotor_speed_final"], w0))
    head = open("free.csv").read().split("\n")[1].split(",")
    rp = run("simulate", "free.yaml", "--airspeed", "40", "--alpha-disk", "8", "--revs", "3", "--plot", "free.png")
    check(rp.returncode == 0 and os.path.getsize("free.png") > 10000, "simulate --plot with the rotor-speed panel")
    check(head[-3:] == ["omega", "omega_dot", "q_drive"], "history columns omega, omega_dot, q_drive")
for bad, what in ((["--airspeed", "40", "--mu", "0.1"], "not both"), (["--alpha-disk", "5"], "goes with --airspeed"),
                  (["--rpm", "-3"], "--rpm must be > 0")):
    r = run("simulate", "free.yaml", *bad)
    check(r.returncode == 1 and what in r.stderr and r.stdout == "", "simulate %s refused: %s" % (bad, r.stderr.strip()))
r = run("stability", "free.yaml", "--collective", "3")
check(r.returncode == 0, "stability of the free-speed model runs at the fixed speed: %s" % r.stderr[-200:])
finish()
