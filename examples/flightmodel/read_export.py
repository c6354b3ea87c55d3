#!/usr/bin/python3
"""Read an aeroblade export with SciPy and use it: the reduced blade, the first-order model and, in an export
written with --linear, the aeroelastic linear model (lti_A .. lti_D with its names).

    python3 read_export.py EXPORT.mat [--omega RAD_S]

Needs NumPy and SciPy (Debian: apt-get install python3-scipy, which brings python3-numpy); without them it says so and
exits 77 (the "skipped" status of ctest and automake).

x = [q; q'] (q: mass-normalised modal coordinates), u = generalised modal forces,
x' = A x + B u, y = C x + D u (docs/export-format.md; outputs named in ss_outputs).
K(Omega) = H Ke + Omega^2 Komega rebuilds the stiffness at another rotor speed (gyroplane, run-up).
SPDX-License-Identifier: GPL-2.0-or-later"""
import argparse
import sys

try:
    import numpy as np
    import scipy.io as sio
    import scipy.linalg as sl
except ImportError as e:
    sys.stderr.write("read_export.py: needs NumPy and SciPy (%s); on Debian: apt-get install python3-scipy "
                     "(with python3-numpy), then run it with that Python (/usr/bin/python3)\n" % e)
    sys.exit(77)

ap = argparse.ArgumentParser()
ap.add_argument("export")
ap.add_argument("--omega", type=float, help="rotor speed (rad/s) for K(Omega); default: the reference")
a = ap.parse_args()

m = sio.loadmat(a.export, squeeze_me=True)
meta = m["meta"]
omega_ref, H = float(meta["omega_ref"]), float(meta["H"])
print("%s: %d modes, %d stations, reference %.4g rad/s, H = %g (exported %s)"
      % (meta["model"], int(meta["modes"]), int(meta["stations"]), omega_ref, H, meta["created"]))

# the first-order model at the reference condition
A, B, C, D = m["ss_A"], m["ss_B"], m["ss_C"], m["ss_D"]
s = np.linalg.eigvals(A)
s = s[s.imag > 0]
s = s[np.argsort(np.abs(s))]
print("reference frequencies (Hz) and damping ratios from eig(A):")
for sk, f in zip(s, np.atleast_1d(m["freq_hz"])):
    print("  %9.4f Hz  zeta %.4f   (solver %9.4f Hz)" % (abs(sk.imag) / (2 * np.pi), -sk.real / abs(sk), f))

# K(Omega) at another rotor speed, and the undamped frequencies there
W = a.omega if a.omega else omega_ref
K = H * m["Ke"] + W * W * m["Komega"]
w2 = sl.eigh(K, m["M"], eigvals_only=True)
print("undamped frequencies at %.4g rad/s (Hz): %s" % (W, np.array2string(np.sqrt(w2) / (2 * np.pi), precision=4)))

# static tip response to a unit generalised force in each mode (y = -C A^-1 B u at steady state)
G0 = -C @ np.linalg.solve(A, B) + D
print("outputs:", list(m["ss_outputs"]))
print("static tip flap per unit modal force (m/N):", np.array2string(G0[0], precision=3))

# the aeroelastic linear model of `export --linear` (lti_* items): named matrices, its steady-state gain
if "lti_A" in m:
    LA, LB, LC, LD = m["lti_A"], m["lti_B"], m["lti_C"], m["lti_D"]
    info = m["lti_info"]
    ins, outs = list(m["lti_input_names"]), list(m["lti_output_names"])
    print("aeroelastic linear model: %d states, inputs %s, outputs %s; rotor speed %.4g rad/s, mu %g (%s)"
          % (LA.shape[0], ins, outs, float(info["rotor_speed"]), float(info["mu"]),
             "time-averaged" if int(info["averaged"]) else "exact"))
    G = LD - LC @ np.linalg.solve(LA, LB)
    print("steady thrust per collective dZ/dtheta_0 = %.6g N/rad, heave damping dZ/dw = %.6g N s/m"
          % (G[outs.index("Z"), ins.index("theta_0")], G[outs.index("Z"), ins.index("w")]))
