#!/usr/bin/python3
"""The export read by GNU Octave through examples/flightmodel/load_aeroblade.m (issue 7 acceptance: "a test
reads the .mat with an independent consumer -- SciPy and Octave where installed -- and checks dimensions,
symmetry of M~ and K~, that eig(ss_A) reproduces the solver's frequencies and damping at the reference
condition, and that K~(Omega) rebuilt at another rotor speed gives frequencies close to a full solve there").
Octave computes (tests/export/check_export.m), this script compares with the solver's own numbers and with
SciPy on the same file. Exit 77 (ctest: skipped) when octave-cli is not installed; scripts/install-deps.sh
installs it (Debian octave, octave-control).  SPDX-License-Identifier: GPL-2.0-or-later"""
import argparse, json, os, shutil, subprocess, sys

try:
    import numpy as np
    import scipy.io as sio
except ImportError:
    print("test_octave.py: NumPy/SciPy not installed (Debian python3-scipy): skipped")
    sys.exit(77)

ap = argparse.ArgumentParser()
ap.add_argument("--cli", required=True)
ap.add_argument("--demo", required=True)
ap.add_argument("--examples", required=True)
ap.add_argument("--work", required=True)
args = ap.parse_args()
octave = shutil.which("octave-cli")
if not octave:
    print("octave-cli not installed: skipped (scripts/install-deps.sh installs Debian's octave)")
    sys.exit(77)
os.makedirs(args.work, exist_ok=True)
os.chdir(args.work)
GHM = os.path.join(args.examples, "ghm.yaml")
here = os.path.dirname(os.path.abspath(__file__))
passed = failed = 0


def check(cond, what):
    global passed, failed
    passed += bool(cond)
    failed += not cond
    print(("ok   " if cond else "FAIL ") + what)


def cli(*a):
    r = subprocess.run([args.cli, *a], capture_output=True, text=True)
    check(r.returncode == 0, "aeroblade %s: %s" % (" ".join(a[:2]), r.stderr.strip()[-200:]))
    return r.stdout


cli("export", GHM, "--format", "mat", "-o", "ghm.mat")
m = sio.loadmat("ghm.mat")
W0 = float(m["meta"][0, 0]["omega_ref"].ravel()[0])
omegas = [0.8 * W0, 1.2 * W0]
code = "addpath('%s'); addpath('%s'); check_export('ghm.mat', [%r %r])" % (
    os.path.join(args.examples, "flightmodel"), here, omegas[0], omegas[1])
r = subprocess.run([octave, "--no-gui", "--norc", "--eval", code], capture_output=True, text=True, timeout=300)
out = {}
for line in r.stdout.splitlines():
    w = line.split()
    if w:
        out[w[0]] = w[1:]
check(r.returncode == 0 and "octave" in out, "Octave ran load_aeroblade + check_export (rc %d): %s"
      % (r.returncode, r.stderr.strip()[-300:]))
if "octave" not in out:
    print("%d passed, %d failed" % (passed, failed))
    sys.exit(1)
num = lambda k: np.array([float(x) for x in out[k]])
n = int(out["n"][0])
# dimensions (spec/export-format.md: n modes, x = [q; q'], 6 outputs, 20 stations of examples/ghm.yaml)
check(n == 8 and out["size_A"] == ["16", "16"] and out["size_B"] == ["16", "8"] and out["size_C"] == ["6", "16"]
      and out["size_shape_w"] == ["20", "8"], "sizes seen by Octave: n %d, A %s, B %s, C %s, shape_w %s"
      % (n, out["size_A"], out["size_B"], out["size_C"], out["size_shape_w"]))
check(out["outputs"] == ["tip_w", "tip_v", "tip_phi", "tip_w_dot", "tip_v_dot", "tip_phi_dot"], "ss_outputs cell array")
# symmetry: U^T M U etc. of symmetric matrices, round-off only
for k in ("M", "Ke", "Komega", "K"):
    a = num("asym_" + k)[0]
    check(a <= 1e-12, "%s~ symmetric in Octave: |X - X'|_1 / |X|_1 = %.3g <= 1e-12" % (k, a))
# eig(ss_A) at the reference condition. Reference: the solver's numbers stored in the export and
# `aeroblade modes --coriolis`; tolerances as in test_export.py (the 8-mode basis drops the Coriolis coupling
# through axial motion: 0.15 % measured on 1L, so 0.5 % on frequency and 2e-4 on damping against the full
# first-order solve; against the kept undamped frequencies and the model's modal damping 0.01: 1e-5, 1e-4)
wn, wd, zeta = num("wn_hz"), num("wd_hz"), num("zeta")
fu = m["freq_undamped_hz"].ravel()
check(wn.size == n and np.max(np.abs(wn / fu - 1)) <= 1e-5,
      "Octave eig(ss_A): |s| vs the kept undamped frequencies, max rel %.3g <= 1e-5" % np.max(np.abs(wn / fu - 1)))
check(np.max(np.abs(zeta / 0.01 - 1)) <= 1e-4, "Octave eig(ss_A): damping vs the model's 0.01 (ghm.yaml), max rel %.3g"
      % np.max(np.abs(zeta / 0.01 - 1)))
full = json.loads(cli("modes", GHM, "--coriolis", "--modes", str(n), "--json"))["modes"]
ff = np.array([x["freq_hz"] for x in full])
e3 = np.max(np.abs(wd / ff - 1))
check(e3 <= 5e-3, "Octave eig(ss_A) damped frequencies vs `modes --coriolis`: max rel %.3g <= 0.5 %%" % e3)
e4 = np.max(np.abs(zeta - m["damping_ratio"].ravel()))
check(e4 <= 2e-4, "Octave eig(ss_A) damping vs the export's damping_ratio (full solve): max abs %.3g <= 2e-4" % e4)
# two independent consumers agree: Octave's eig and numpy's on the same matrix
ev = np.linalg.eigvals(m["ss_A"])
ev = np.sort(np.abs(ev[ev.imag > 0])) / (2 * np.pi)
check(np.max(np.abs(wn / ev - 1)) <= 1e-12, "Octave = NumPy on eig(ss_A): max rel %.3g <= 1e-12" % np.max(np.abs(wn / ev - 1)))
check(num("Asys_diff")[0] <= 1e-14, "ab.Asys(omega_ref) rebuilds ss_A (rel %.3g)" % num("Asys_diff")[0])
# K(Omega) at 0.8 and 1.2 omega_ref vs full `aeroblade modes --omega W` (Rayleigh-Ritz on the reference-speed
# basis: upper bounds, lowest 7 within 0.5 %, as measured by test_export.py with SciPy: <= 0.28 %)
for i, W in enumerate(omegas):
    fr = num("K_hz_%d" % (i + 1))
    fl = np.array([x["freq_hz"] for x in json.loads(cli("modes", GHM, "--omega", repr(W), "--modes", str(n),
                                                         "--json"))["modes"]])
    rel = fr[:7] / fl[:7] - 1
    check(np.max(np.abs(rel)) <= 5e-3 and np.min(rel) >= -1e-9,
          "Octave K(%.1f omega_ref): lowest 7 within 0.5 %% of a full solve and above it (max %.3g, min %.3g)"
          % (omegas[i] / W0, np.max(np.abs(rel)), np.min(rel)))
# the export loaded by Octave and saved again, uncompressed (-v6) and compressed (-v7, Octave's zlib; char data as
# 16-bit codes): the runtime loads both and flies the very same hub loads as from the original
r = subprocess.run([octave, "--no-gui", "--norc", "--eval",
                    "d = load('ghm.mat'); save('-v6', 'oct_v6.mat', '-struct', 'd'); "
                    "save('-v7', 'oct_v7.mat', '-struct', 'd'); disp('saved')"], capture_output=True, text=True, timeout=300)
check("saved" in r.stdout, "Octave re-saves the export as -v6 and -v7: %s" % r.stderr.strip()[-200:])


def fly(path, csv):
    p = subprocess.run([args.demo, path, csv], capture_output=True, text=True, timeout=300)
    if p.returncode != 0 or not os.path.exists(csv):
        return "rc %d: %s" % (p.returncode, p.stderr.strip()[-300:])
    return open(csv).read().split("\n", 1)[1]  # without the first comment line (it names the input file)


ref = fly("ghm.mat", "fly_ref.csv")
for v in ("v6", "v7"):
    got = fly("oct_%s.mat" % v, "fly_%s.csv" % v)
    check(got == ref and not got.startswith("rc "), "Octave -%s re-save flies bit-identical hub loads (%s)" % (v, got[:200] if got != ref else "same"))
sysl = out.get("sys", ["none"])
check(sysl[0] == "ss" and float(sysl[1]) <= 1e-12,
      "ss(A, B, C, D) built by load_aeroblade (Octave control package), poles = eig(A): %s" % " ".join(sysl))
# the aeroelastic linear model (export --linear): load_aeroblade returns a named ss; its steady-state gain equals the
# one NumPy computes from the same file, and its names are the file's
cli("export", GHM, "--linear", "--format", "mat", "-o", "ghm_lin.mat")
ml = sio.loadmat("ghm_lin.mat", squeeze_me=True)
G = ml["lti_D"] - ml["lti_C"] @ np.linalg.solve(ml["lti_A"], ml["lti_B"])
code = ("addpath('%s'); ab = load_aeroblade('ghm_lin.mat'); L = ab.lti; "
        "if isstruct(L), G = L.D - L.C * (L.A \\ L.B); k = 'struct'; sn = L.state_names{1}; "
        "else G = dcgain(L); k = class(L); sn = L.stname{1}; end; "
        "printf('lti %%s %%d %%.17g %%.17g\\n', k, size(G, 2), G(3, 7), G(7, 3)); printf('lti_state1 %%s\\n', "
        "strrep(sn, ' ', '_'));") % os.path.join(args.examples, "flightmodel")
r = subprocess.run([octave, "--no-gui", "--norc", "--eval", code], capture_output=True, text=True, timeout=300)
lo = {w[0]: w[1:] for w in (line.split() for line in r.stdout.splitlines()) if w}
ok = "lti" in lo and len(lo["lti"]) == 4
check(ok and lo["lti"][0] == "ss", "Octave: load_aeroblade's ab.lti is a named ss (%s)" % (lo.get("lti", r.stderr[-200:])))
if ok:
    gz, gq = float(lo["lti"][2]), float(lo["lti"][3])
    check(abs(gz / G[2, 6] - 1) <= 1e-9 and abs(gq / G[6, 2] - 1) <= 1e-9,
          "Octave dcgain = NumPy D - C A^-1 B: Z/theta_0 %.6g (%.6g), Q/w %.6g (%.6g)" % (gz, G[2, 6], gq, G[6, 2]))
check(lo.get("lti_state1", [""])[0] == str(ml["lti_state_names"][0]).replace(" ", "_"),
      "state names through Octave: %s" % lo.get("lti_state1"))
print("%d passed, %d failed" % (passed, failed))
sys.exit(1 if failed else 0)
