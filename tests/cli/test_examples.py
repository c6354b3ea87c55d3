#!/usr/bin/env python3
"""The bundled examples against published and independently computed values (issue: flap-lag-torsion element,
coupled real blades, BModes models). For both elements (timoshenko, flt):
  - BO-105 uniform blade (seed 003 = Theodore & Celi 2002, Table 1): 1F/1L/1T within 0.1 % of 1.1253/0.7316/3.1806 per rev
    (tuning targets); 2F, 2L, 3F, 2T within 0.5 % of the paper's 3.4141, 4.4860, 7.6743, 9.1375 and within 0.15 % of the exact
    uniform-beam values, computed here independently: a 400-element Hermite FE of the rotating Rayleigh beam in SciPy
    (bending with rotary inertia, centrifugal tension m Omega^2 (R^2 - x^2)/2, lag spin softening), and the closed-form torsion
    omega_T^2 = ((2n-1) pi/(2R))^2 GJ/(I_f + I_l) + Omega^2 (I_l - I_f)/(I_l + I_f);
  - NREL 5-MW blade: Timoshenko (shear-rigid) and flt agree within 0.3 % on the first 8 modes at 0 and 12.1 rpm;
  - BModes Test01 (non-uniform, twisted, offset blade at 60 rpm) runs through the importer with both elements, which agree
    within 0.3 % on the first 10 modes (120 elements).
Prints the tables (for the issue's closing note) and "N passed, N failed"."""
import argparse, json, math, os, subprocess, sys
try:
    import numpy as np, scipy.linalg as sl
except ImportError:
    print("test_examples.py: NumPy/SciPy not installed (Debian python3-scipy): skipped")
    sys.exit(77)

ap = argparse.ArgumentParser()
ap.add_argument("--cli"); ap.add_argument("--examples"); ap.add_argument("--reference"); ap.add_argument("--work")
A = ap.parse_args()
os.makedirs(A.work, exist_ok=True)
passed = failed = 0

def check(cond, what):
    global passed, failed
    if cond:
        passed += 1
    else:
        failed += 1
        print("FAIL", what)

def modes(model, *extra):
    p = subprocess.run([A.cli, "modes", model, "--json"] + list(extra), capture_output=True, text=True, timeout=600)
    if p.returncode != 0:
        print("modes failed:", model, extra, p.stderr.strip())
        return None
    return json.loads(p.stdout)

def rel(a, b):
    return abs(a - b) / abs(b)

def rayleigh_beam(EI, m, Irot, R, Om, lag, n=400, nm=3, Iflap_stiff=0.0):
    """Rotating uniform Rayleigh cantilever clamped at the rotor centre, Hermite FE (independent of aeroblade)."""
    L = R / n; N = n + 1
    K = np.zeros((2 * N, 2 * N)); M = np.zeros_like(K)
    g, w = np.polynomial.legendre.leggauss(6)
    for el in range(n):
        x0 = el * L; idx = [2 * el, 2 * el + 1, 2 * el + 2, 2 * el + 3]
        ke = np.zeros((4, 4)); me = np.zeros((4, 4))
        for gi, wi in zip(g, w):
            xi = (gi + 1) / 2; x = x0 + xi * L
            H = np.array([1 - 3 * xi**2 + 2 * xi**3, L * (xi - 2 * xi**2 + xi**3), 3 * xi**2 - 2 * xi**3, L * (-xi**2 + xi**3)])
            dH = np.array([-6 * xi + 6 * xi**2, L * (1 - 4 * xi + 3 * xi**2), 6 * xi - 6 * xi**2, L * (-2 * xi + 3 * xi**2)]) / L
            d2H = np.array([-6 + 12 * xi, L * (-4 + 6 * xi), 6 - 12 * xi, L * (-2 + 6 * xi)]) / L**2
            T = m * Om**2 * (R**2 - x**2) / 2
            ke += wi * L / 2 * (EI * np.outer(d2H, d2H) + (T + Iflap_stiff * Om**2) * np.outer(dH, dH)
                                - (m * Om**2 * np.outer(H, H) if lag else 0))
            me += wi * L / 2 * (m * np.outer(H, H) + Irot * np.outer(dH, dH))
        K[np.ix_(idx, idx)] += ke; M[np.ix_(idx, idx)] += me
    return np.sqrt(sl.eigh(K[2:, 2:], M[2:, 2:], eigvals_only=True)[:nm])

# --- BO-105 ----------------------------------------------------------------------------------------------
R, Om, m = 4.912, 44.4, 5.8
EIf, EIl, GJ, If, Il = 71414.6, 200473.0, 5078.5, 0.00040896, 0.0284
fl = rayleigh_beam(EIf, m, If, R, Om, False, Iflap_stiff=If) / Om
lg = rayleigh_beam(EIl, m, Il, R, Om, True) / Om
k = (Il - If) / (Il + If)
tor = [math.sqrt(((2 * n - 1) * math.pi / (2 * R))**2 * GJ / (If + Il) / Om**2 + k) for n in (1, 2)]
exact = {"1F": fl[0], "2F": fl[1], "3F": fl[2], "1L": lg[0], "2L": lg[1], "1T": tor[0], "2T": tor[1]}
paper = {"1F": 1.1253, "1L": 0.7316, "1T": 3.1806, "2F": 3.4141, "2L": 4.4860, "3F": 7.6743, "2T": 9.1375}
print("BO-105 uniform blade, per rev: label, exact uniform beam, seed 003 table 1, timoshenko, flt")
rows = {}
for el in ("timoshenko", "flt"):
    j = modes(os.path.join(A.examples, "bo105.yaml"), "--element", el, "--modes", "7")
    check(j is not None, "bo105 %s ran" % el)
    if j is None:
        continue
    got = {x["label"]: x["per_rev"] for x in j["modes"]}
    rows[el] = got
    for lab in ("1F", "1L", "1T"):
        # tuning targets (seed 003 table 1, "present study" column): within 0.1 % by construction
        check(lab in got and rel(got[lab], paper[lab]) < 1e-3, "bo105 %s %s %.5f vs %.4f (0.1 %%)" % (el, lab, got.get(lab, 0), paper[lab]))
    for lab in ("2F", "2L", "3F", "2T"):
        # seed 003 table 1 (4 flt elements): within 0.5 %; exact uniform beam (computed above): within 0.15 %
        check(lab in got and rel(got[lab], paper[lab]) < 5e-3, "bo105 %s %s %.5f vs seed 003 %.4f (0.5 %%)" % (el, lab, got.get(lab, 0), paper[lab]))
        check(lab in got and rel(got[lab], exact[lab]) < 1.5e-3, "bo105 %s %s %.5f vs exact %.5f (0.15 %%)" % (el, lab, got.get(lab, 0), exact[lab]))
for lab in ("1L", "1F", "1T", "2F", "2L", "3F", "2T"):
    print("  %-3s %8.4f %8.4f %8.4f %8.4f" % (lab, exact[lab], paper[lab], rows.get("timoshenko", {}).get(lab, float("nan")),
                                          rows.get("flt", {}).get(lab, float("nan"))))

# --- NREL 5-MW: Timoshenko vs flt ------------------------------------------------------------------------
for rpm in ("0", "12.1"):
    jt = modes(os.path.join(A.examples, "nrel5mw.yaml"), "--rpm", rpm, "--modes", "8")
    jf = modes(os.path.join(A.examples, "nrel5mw.yaml"), "--rpm", rpm, "--modes", "8", "--element", "flt")
    check(jt is not None and jf is not None, "nrel5mw ran at %s rpm" % rpm)
    if jt and jf:
        print("NREL 5-MW at %s rpm (Hz): label, timoshenko, flt, rel. diff" % rpm)
        for a, b in zip(jt["modes"], jf["modes"]):
            d = rel(b["freq_hz"], a["freq_hz"])
            print("  %-3s %-3s %9.5f %9.5f %8.2e" % (a["label"], b["label"], a["freq_hz"], b["freq_hz"], d))
            # cross-formulation (issue acceptance): within 0.3 % for the first 8 modes
            check(a["label"] == b["label"] and d < 3e-3, "nrel5mw %s rpm %s: timoshenko %.5f vs flt %.5f Hz" % (rpm, a["label"], a["freq_hz"], b["freq_hz"]))

# --- BModes Test01 through the importer --------------------------------------------------------------------
bmi = os.path.join(A.reference, "bmodes", "Test01_nonunif_blade.bmi")
# 120 elements: the file's own 12-element mesh under-resolves the non-uniform properties (see beam/README.md)
jt = modes(bmi, "--modes", "10", "--elements", "120")
jf = modes(bmi, "--modes", "10", "--element", "flt", "--elements", "120")
check(jt is not None and jf is not None, "BModes Test01 ran with both elements")
if jt and jf:
    print("BModes Test01 (Hz at %.4g rpm): label, timoshenko, flt" % (jt["rotor_speed"] * 30 / math.pi))
    for a, b in zip(jt["modes"], jf["modes"]):
        print("  %-3s %-3s %10.5f %10.5f" % (a["label"], b["label"], a["freq_hz"], b["freq_hz"]))
        check(rel(b["freq_hz"], a["freq_hz"]) < 3e-3, "Test01 %s timoshenko vs flt within 0.3 %%" % a["label"])

print("%d passed, %d failed" % (passed, failed))
sys.exit(0 if failed == 0 and passed > 0 else 1)
