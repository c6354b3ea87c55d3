#!/usr/bin/python3
"""Seed 000's trend (Nair & Mohan, Fig. 2: the regressing-lag damping of a hingeless rotor on a pitch/roll body at
zero collective "settles to constant values" as Peters-He harmonics are added): examples/ghm_body.yaml at its rotor
speed and zero collective with Peters-He M x M = 2 x 2, 4 x 4, 6 x 6, 8 x 8. The increments of the regressing lag's
real part must shrink, each below 0.7 of the one before (measured 0.48 and 0.43), and the last must be below 0.3 % of
the value (measured 0.19 %). docs/theory.md "Trends" has the loaded rotor (CT 0.0065), where the blade-passage
harmonics 4k +- 1 keep moving it.
SPDX-License-Identifier: GPL-2.0-or-later"""
import argparse, json, os, re, subprocess, sys

ap = argparse.ArgumentParser()
ap.add_argument("--cli", required=True)
ap.add_argument("--examples", required=True)
ap.add_argument("--work", required=True)
args = ap.parse_args()
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from ab_check import check, finish
os.makedirs(args.work, exist_ok=True)

src = open(os.path.join(args.examples, "ghm_body.yaml")).read()
# the example's relative file names resolved against examples/
src = re.sub(r"(ghm_sections\.csv|ghm_airfoil\.c81)", lambda m: os.path.join(args.examples, m.group(1)), src)
check("harmonics: 4" in src, "ghm_body.yaml has Peters-He with 4 harmonics")
real = []
for M in (2, 4, 6, 8):
    path = os.path.join(args.work, "body_%d.yaml" % M)
    open(path, "w").write(src.replace("harmonics: 4", "harmonics: %d\n    polynomials: %d" % (M, M)))
    r = subprocess.run([args.cli, "stability", path, "--collective", "0", "--json"], capture_output=True, text=True,
                       timeout=600)
    check(r.returncode == 0, "stability with Peters-He %d x %d: %s" % (M, M, r.stderr[-300:]))
    if r.returncode != 0:
        finish()
    modes = json.loads(r.stdout)["points"][0]["modes"]
    rl = [m for m in modes if m["label"] == "regressing lag"]
    check(len(rl) == 1, "one regressing lag mode at M = %d" % M)
    real.append(rl[0]["real"])
    print("Peters-He %d x %d: regressing lag real part %.5f 1/s, %.4f Hz" % (M, M, rl[0]["real"], rl[0]["freq_hz"]))
inc = [abs(real[k + 1] - real[k]) for k in range(3)]
print("increments: %s 1/s" % ", ".join("%.5f" % x for x in inc))
check(inc[1] < 0.7 * inc[0] and inc[2] < 0.7 * inc[1],
      "the increments shrink (ratios %.2f, %.2f < 0.7): the damping settles (seed 000 Fig. 2)"
      % (inc[1] / inc[0], inc[2] / inc[1]))
check(inc[2] < 3e-3 * abs(real[3]), "last increment %.3f %% of the damping (< 0.3 %%)" % (100 * inc[2] / abs(real[3])))
finish()
