#!/usr/bin/env python3
"""Fan diagrams and stiffness-factor studies through the CLI (issue: fan, gyroscopic and damped modes, H studies).
Verification:
  - fan of the uniform Wright/Bir beam over lambda 0..12 (lambda = Omega in rad/s for that beam): branches 1F, 2F, 3F equal
    Wright et al. 1982 (Bir 2009 Table 3a, tests/reference/rotating_beam_wright1982.csv) within 0.05 % at every point;
  - small-speed Southwell coefficient of 1F: 1.192 (exact series: d(omega^2)/d(Omega^2) at Omega = 0 from the Frobenius
    solution in rotating_beam_exact_hub0.csv, (3.681647^2 - 3.516015^2)/1 = 1.1921 to first order) within 1 %;
  - non-rotating: every frequency scales exactly as sqrt(H) (1e-9);
  - rotating: H = 2 equals an independently built model whose stiffness columns were doubled in the input (1e-9);
  - plots: PNG/SVG/PDF files are valid images of sensible size.
Prints "N passed, N failed"."""
import argparse, csv, json, math, os, shutil, struct, subprocess, sys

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

def run(*args):
    p = subprocess.run([A.cli] + list(args), capture_output=True, text=True, timeout=600)
    if p.returncode != 0:
        print("command failed:", " ".join(args), p.stderr.strip())
    return p.returncode, p.stdout, p.stderr

def rel(a, b):
    return abs(a - b) / abs(b)

def read_ref(name):
    rows = [l for l in open(os.path.join(A.reference, name)) if not l.startswith("#")]
    return list(csv.DictReader(rows))

beam = os.path.join(A.examples, "uniform_beam.yaml")

# --- fan over lambda 0..12 against Wright 1982 -------------------------------------------------------------
png = os.path.join(A.work, "fan.png")
rc, out, err = run("fan", beam, "--omega", "0:12:13", "--modes", "12", "--json", "--plot", png, "--quiet")
check(rc == 0, "fan exit 0")
if rc == 0:
    j = json.loads(out)
    for k in ("command", "points", "branches", "crossings"):
        check(k in j, "fan JSON has %s" % k)
    check(len(j["points"]) == 13, "13 sweep points")
    br = {b["label"]: b for b in j["branches"]}
    wright = read_ref("rotating_beam_wright1982.csv")
    for lab, col in (("1F", "mode1"), ("2F", "mode2"), ("3F", "mode3")):
        check(lab in br, "branch %s present" % lab)
        if lab not in br:
            continue
        b = br[lab]
        worst = 0
        for i, row in enumerate(wright):
            lam = float(row["lambda"])
            k = min(range(len(b["rotor_speed"])), key=lambda q: abs(b["rotor_speed"][q] - lam))
            if abs(b["rotor_speed"][k] - lam) > 1e-9:
                continue
            w = b["freq_hz"][k] * 2 * math.pi
            worst = max(worst, rel(w, float(row[col])))
        # tolerance 0.05 %: issue acceptance vs Wright et al. 1982 (3 printed decimals -> <= 0.015 % rounding at lambda >= 0)
        check(worst < 5e-4, "%s branch within 0.05 %% of Wright 1982 at every lambda (worst %.4f %%)" % (lab, 100 * worst))
    if "1F" in br and br["1F"]["southwell"] is not None:
        # exact small-speed Southwell coefficient of 1F: 1.192 (Wright 1982 series; issue acceptance: within 1 %)
        check(rel(br["1F"]["southwell"], 1.192) < 0.01, "1F Southwell %.4f vs 1.192 within 1 %%" % br["1F"]["southwell"])
    else:
        check(False, "1F Southwell coefficient fitted")
    # branch labels never jump: each branch keeps one type across the sweep
    check(all(b["type"] in ("flap", "lag", "torsion", "axial") for b in j["branches"]), "branch types valid")
    # 1F crosses 1/rev? For this beam omega_1F > Omega everywhere (3.5 rad/s at 0, 13.2 at 12): no 1/rev crossing for 1F
    check(not any(c["branch"] == "1F" and c["per_rev_line"] == 1 for c in j["crossings"]), "1F never crosses 1/rev (stiff hingeless)")
    cr = [c for c in j["crossings"] if c["branch"] == "1F" and c["per_rev_line"] == 2]
    # 1F meets 2/rev where omega = 2 Omega: between lambda 3 (4.797 > 6) ... at lambda 3, 2 Omega = 6 > 4.797: crossing between 2 and 3
    check(len(cr) == 1 and 2.0 < cr[0]["rotor_speed"] < 3.0, "1F crosses 2/rev between lambda 2 and 3")

def png_ok(p):
    if not os.path.exists(p):
        return False
    b = open(p, "rb").read(32)
    if b[:8] != b"\x89PNG\r\n\x1a\n":
        return False
    w, h = struct.unpack(">II", b[16:24])
    return w >= 400 and h >= 300 and os.path.getsize(p) > 5000

check(png_ok(png), "fan PNG is a valid image of sensible size")
svg = os.path.join(A.work, "fan.svg")
rc, out, err = run("fan", beam, "--omega", "0:12:7", "--modes", "4", "--plot", svg, "--per-rev", "--quiet")
check(rc == 0 and os.path.exists(svg) and "<svg" in open(svg).read(2000), "fan SVG written")
pdf = os.path.join(A.work, "fan.pdf")
rc, out, err = run("fan", beam, "--omega", "0:12:7", "--modes", "4", "--plot", pdf, "--quiet")
check(rc == 0 and os.path.exists(pdf) and open(pdf, "rb").read(5) == b"%PDF-", "fan PDF written")
# NREL 5-MW fan (issue 18): the eight n/rev lines all end on the right edge within the lowest fifth of the plot; each is
# named once, just outside the box (graph x 1.025), the labels at least a text line (0.035 of the height) apart and
# inside the height, each with a leader from its line's end (read back from the gnuplot script, AEROBLADE_PLOT_SCRIPT)
import re
nrel = os.path.join(A.examples, "nrel5mw.yaml")
fnp, gp = os.path.join(A.work, "fan_nrel.png"), os.path.join(A.work, "fan_nrel.gp")
p = subprocess.run([A.cli, "fan", nrel, "--rpm", "0:15:16", "--plot", fnp, "--quiet"], capture_output=True, text=True,
                   timeout=600, env=dict(os.environ, AEROBLADE_PLOT_SCRIPT=gp))
txt = open(gp).read() if p.returncode == 0 else ""
lab = re.findall(r"set label '(\d+)/rev' at graph ([-\d.e]+), graph ([-\d.e]+) left", txt)
ys = sorted(float(y) for _, _, y in lab)
check(p.returncode == 0 and png_ok(fnp), "NREL fan PNG written")
check(sorted(int(n) for n, _, _ in lab) == list(range(1, 9)) and all(float(x) == 1.025 for _, x, _ in lab),
      "NREL fan: 1..8/rev each labelled once at the right edge outside the box: %s" % lab)
check(ys and ys[0] >= 0 and ys[-1] <= 1 and all(b - a >= 0.035 - 1e-5 for a, b in zip(ys, ys[1:])),
      "NREL fan: right-edge labels a text line apart: %s" % ys)
check(txt.count("to graph 1.02, graph") == 8, "NREL fan: a leader per label")
# --per-rev changes the text table too: the rows are omega / Omega (the JSON's per_rev), "-" at rest
rc, out, err = run("fan", nrel, "--rpm", "0:15:4", "--per-rev", "--quiet")
rcj, outj, _ = run("fan", nrel, "--rpm", "0:15:4", "--json", "--quiet")
if rc == 0 and rcj == 0:
    rows = [l.split() for l in out.splitlines() if re.match(r"^[ *]\s*\d+\.\d\d\s", l)]
    br = json.loads(outj)["branches"]
    check("frequencies per rev" in out and len(rows) == 4 and rows[0][1:] == ["-"] * len(br),
          "fan --per-rev table: per-rev header, '-' at rest (%s)" % (rows[:1],))
    worst = max(abs(float(rows[i][-len(br) + b]) - br[b]["per_rev"][i]) for i in (1, 2, 3) for b in range(len(br)))
    check(worst <= 5e-5, "fan --per-rev table = JSON per_rev to the 4 printed decimals (worst %.2g)" % worst)
for f in (fnp, gp):
    if os.path.exists(f):
        os.remove(f)
msp = os.path.join(A.work, "shapes.png")
rc, out, err = run("modes", os.path.join(A.examples, "nrel5mw.yaml"), "--modes", "6", "--plot", msp)
check(rc == 0 and png_ok(msp), "mode-shape PNG (three panels) written")
rc, out, err = run("fan", beam, "--omega", "0:12:7", "--plot", os.path.join(A.work, "fan.gif"))
check(rc == 1 and ".png, .svg or .pdf" in err, "unknown plot extension refused")
rc, out, err = run("fan", beam, "--rpm", "0:100")
check(rc == 1 and "FROM:TO:N" in err, "bad range refused")
for rng, msg in [("100", 'expects FROM:TO:N (e.g. 0:500:51), got "100"'), ("-10:100:5", "need 0 <= FROM < TO"),
                 ("100:0:5", "need FROM < TO"), ("0:100:1", "2 <= N <= 100000")]:
    rc, out, err = run("fan", beam, "--rpm", rng)
    check(rc == 1 and msg in err and out == "", "fan --rpm %s refused with '%s' (got %d: %s)" % (rng, msg, rc, err.strip()))

# --- H study: sqrt(H) scaling when not rotating ------------------------------------------------------------
Hs = [0.5, 0.75, 1.0, 1.5, 2.0]
rc, out, err = run("hstudy", beam, "--H", ",".join(map(str, Hs)), "--rpm", "0", "--modes", "6", "--json")
check(rc == 0, "hstudy non-rotating exit 0")
if rc == 0:
    cases = json.loads(out)["cases"]
    check([c["H"] for c in cases] == Hs, "hstudy cases in order")
    base = cases[2]["modes"]
    worst = 0
    for c in cases:
        for m, m1 in zip(c["modes"], base):
            worst = max(worst, rel(m["omega"], m1["omega"] * math.sqrt(c["H"])))
    # exact: K = H Ke with Komega unused at Omega = 0, so omega(H) = sqrt(H) omega(1) to rounding (1e-9)
    check(worst < 1e-9, "non-rotating frequencies scale as sqrt(H) (worst rel %.2e)" % worst)
    check(json.loads(out)["max_residual"] < 1e-4, "non-rotating H-study residuals <= 1e-4")

# --- H study rotating vs an independently built model with doubled stiffness ------------------------------
rc, out, err = run("hstudy", beam, "--H", "2", "--modes", "6", "--json")
rc2 = -1
sc = os.path.join(A.work, "beam_stiff2.yaml")
txt = open(beam).read()
txt = txt.replace("[0.0,    100.0, 1.0e8, 1.0e9, 1.0e5, 1.0e12, 0.5, 5.0]", "[0.0,    100.0, 2.0e8, 2.0e9, 2.0e5, 2.0e12, 0.5, 5.0]")
txt = txt.replace("[31.623, 100.0, 1.0e8, 1.0e9, 1.0e5, 1.0e12, 0.5, 5.0]", "[31.623, 100.0, 2.0e8, 2.0e9, 2.0e5, 2.0e12, 0.5, 5.0]")
check("2.0e8" in txt, "scaled model written")
open(sc, "w").write(txt)
rc2, out2, err2 = run("modes", sc, "--modes", "6", "--json")
if rc == 0 and rc2 == 0:
    a = json.loads(out)["cases"][0]["modes"]
    b = json.loads(out2)["modes"]
    worst = max(rel(x["omega"], y["omega"]) for x, y in zip(sorted(a, key=lambda m: m["omega"]), b))
    # same physics two ways: H = 2 on K_e versus stiffness columns doubled in the input (rounding only)
    check(worst < 1e-9, "H = 2 equals the model with doubled stiffness (worst rel %.2e)" % worst)
    # residual of (H Ke + Omega^2 Komega) x = omega^2 M x for every mode of the rotating H study (ARPACK tol 1e-13;
    # points from the reduced basis are accepted at <= 1e-4, whose eigenvalue error is ~ residual^2 ~ 1e-8 or less)
    j = json.loads(out)
    check(j["max_residual"] < 1e-4, "rotating H-study residuals <= 1e-4 (max %.2e)" % j["max_residual"])
else:
    check(False, "hstudy/modes for the scaled comparison ran")
# --H also takes a range FROM:TO:N (cli.h ab_cli_opt_values): 0.5:2:4 is the list 0.5,1,1.5,2, point for point
rc, out, err = run("hstudy", beam, "--H", "0.5:2:4", "--rpm", "0", "--modes", "4", "--json")
rc2, out2, err2 = run("hstudy", beam, "--H", "0.5,1,1.5,2", "--rpm", "0", "--modes", "4", "--json")
check(rc == 0 and rc2 == 0 and [c["H"] for c in json.loads(out)["cases"]] == [0.5, 1.0, 1.5, 2.0] and
      [[m["omega"] for m in c["modes"]] for c in json.loads(out)["cases"]] ==
      [[m["omega"] for m in c["modes"]] for c in json.loads(out2)["cases"]], "hstudy --H 0.5:2:4 = --H 0.5,1,1.5,2")
rc, out, err = run("hstudy", beam, "--H", "0.5,0,1")
check(rc == 1 and "--H expects stiffness factors > 0 (e.g. 0.5,0.75,1,1.5,2), got 0" in err, "hstudy --H with a zero refused")
hp = os.path.join(A.work, "hstudy.png")
rc, out, err = run("hstudy", os.path.join(A.examples, "bo105.yaml"), "--H", "0.5,0.75,1,1.5,2", "--plot", hp)
check(rc == 0 and png_ok(hp), "hstudy PNG written")


# --- lag damper on a stiff articulated blade: damping ratio = c / (2 I_zeta omega_zeta) (single-DOF) -------
# Rigid uniform blade hinged at e = 5 % R: I_zeta = m (R - e)^3 / 3, omega_zeta^2 = Omega^2 3e/(2(1-e)) (e as a fraction
# of R; Johnson, Helicopter Theory, 1980, sec. 9.3). Equation I zeta'' + c zeta' + I omega^2 zeta = 0 gives
# zeta = c / (2 I omega) exactly (issue acceptance: within 1 %; the blade is stiff, EI = 1e10, so it is rigid to ~1e-4).
R, ef, m, Om = 5.0, 0.05, 10.0, 30.0
e = ef * R
I = m * (R - e) ** 3 / 3
wz = Om * math.sqrt(3 * ef / (2 * (1 - ef)))
c = 0.2 * I * wz  # zeta = 0.1
lag = os.path.join(A.work, "lagdamper.yaml")
open(lag, "w").write("""name: stiff articulated blade with a lag damper
rotor: {blades: 4, radius: %g, speed: %g}
blade:
  root: {type: hinged, offset: %g, pitch_spring: 1.0e6, lag_damper: %.12g}
  elements: 10
  sections:
    columns: [r, mass, EI_flap, EI_lag, GJ, EA, I_flap, I_lag]
    rows:
      - [%g, %g, 1.0e10, 1.0e10, 1.0e9, 1.0e13, 0.001, 0.01]
      - [%g, %g, 1.0e10, 1.0e10, 1.0e9, 1.0e13, 0.001, 0.01]
""" % (R, Om, e, c, e, m, R, m))
rc, out, err = run("modes", lag, "--modes", "4", "--json")
check(rc == 0, "damped modes of the lag-damper blade")
if rc == 0:
    j = json.loads(out)
    check(j.get("coriolis") is True, "lag damper switches to the damped solve")
    lags = [x for x in j["modes"] if x["type"] == "lag"]
    check(len(lags) >= 1, "lag mode found")
    if lags:
        z = lags[0]["damping_ratio"]
        check(rel(z, 0.1) < 0.01, "lag damping ratio %.5f vs c/(2 I omega) = 0.1 within 1 %%" % z)
        wn = lags[0]["omega"] / math.sqrt(1 - z * z)
        check(rel(wn, wz) < 0.01, "undamped lag frequency %.4f vs rigid-blade %.4f rad/s" % (wn, wz))

# --- H-study response (seed 004 fig 9): tip flap versus time for each H, from rest; steady deflection falls with H ----
ghm = os.path.join(A.examples, "ghm.yaml")
if os.path.exists(ghm):
    rc, out, err = run("hstudy", ghm, "--H", "0.5,0.75,1,1.5,2", "--response", "--revs", "3", "--json", "--quiet",
                       "--plot", os.path.join(A.work, "ghm_h.png"))
    check(rc == 0, "hstudy --response on ghm.yaml")
    if rc == 0:
        cases = json.loads(out)["cases"]
        check(all("response" in c and len(c["response"]["time"]) == len(c["response"]["tip_flap"]) > 100 for c in cases),
              "every case has a response history")
        per = int(round(360 / 2.0))  # dpsi = 2 deg in ghm.yaml
        mean = [sum(c["response"]["tip_flap"][-per:]) / per for c in cases]
        # seed 004 fig 9: a stiffer blade deflects less; strictly decreasing with H
        check(all(mean[i] > mean[i + 1] for i in range(len(mean) - 1)), "steady tip deflection decreases with H: %s" % mean)
        check(png_ok(os.path.join(A.work, "ghm_h_response.png")) and png_ok(os.path.join(A.work, "ghm_h_velocity.png")),
              "response and velocity plots written")
    # issue 18: every factor that shaped the result is in the JSON; the table's max |velocity| is over the last
    # revolution (as its header says), equal to the JSON's last_revolution summary and to the history's own last
    # revolution; each file written is announced on stderr ("wrote PATH"), and not with --quiet
    hp2 = os.path.join(A.work, "ghm_f.png")
    args = ("hstudy", ghm, "--H", "0.5,2", "--H-flap", "2", "--mass-factor", "1.1", "--response", "--revs", "3")
    rc, out, err = run(*(args + ("--json", "--plot", hp2)))
    rct, outt, errt = run(*(args + ("--quiet",)))
    check(rc == 0 and rct == 0, "hstudy --H-flap 2 --mass-factor 1.1 --response ran")
    if rc == 0 and rct == 0:
        j = json.loads(out)
        check(j["factors"] == {"flap": 2, "lag": 1, "torsion": 1, "axial": 1, "mass": 1.1, "damping": 1} and
              j["revs"] == 3 and j["dpsi"] == 2 and j["rotor_speed"] > 0 and j["reduced_modes"] > 0,
              "hstudy JSON records the factors, revs, dpsi, modes: %s" % {k: j.get(k) for k in ("factors", "revs", "dpsi")})
        want = ["wrote " + hp2] + ["wrote " + os.path.join(A.work, "ghm_f_%s.png" % w) for w in ("response", "velocity")]
        check([l for l in err.splitlines() if l.startswith("wrote ")] == want, "hstudy announces its three files: %s" % err)
        check("wrote" not in errt, "--quiet: no announcement")
        rows = [l.split() for l in outt.splitlines()[-2:]]
        for c, row in zip(j["cases"], rows):
            lr, r = c["response"]["last_revolution"], c["response"]
            last = r["tip_flap_velocity"][-per:]
            check(float(row[0]) == c["H"] and rel(float(row[4]), lr["max_abs_tip_flap_velocity"]) < 1e-4 and
                  lr["max_abs_tip_flap_velocity"] == max(abs(v) for v in last) and
                  max(abs(v) for v in r["tip_flap_velocity"]) > 1.05 * lr["max_abs_tip_flap_velocity"],
                  "H %g: max |velocity| over the last revolution %s (table) = %g (JSON), below the start-up peak %g"
                  % (c["H"], row[4], lr["max_abs_tip_flap_velocity"], max(abs(v) for v in r["tip_flap_velocity"])))
    for f in [hp2] + [os.path.join(A.work, "ghm_f_%s.png" % w) for w in ("response", "velocity")]:
        if os.path.exists(f):
            os.remove(f)

# one labelling rule across commands: at 260 rpm the articulated blade's modes carry the same labels whatever the sweep
# (the branches keep their MAC-tracked names under "branch"), and hstudy at H = 1 names the GHM modes as modes does
art = os.path.join(A.examples, "articulated.yaml")
labels = []
for rng in ("0:300:31", "250:260:3"):
    rc, out, _ = run("fan", art, "--rpm", rng, "--json")
    pt = [q for q in json.loads(out)["points"] if abs(q["rpm"] - 260.0) < 1e-9] if rc == 0 else []
    labels.append([m["label"] for m in pt[0]["modes"]] if pt else None)
    check(pt and all("branch" in m for m in pt[0]["modes"]), "fan %s: every mode names its branch" % rng)
check(labels[0] is not None and labels[0] == labels[1], "fan labels at 260 rpm independent of the sweep: %s / %s" %
      (labels[0], labels[1]))
ghm = os.path.join(A.examples, "ghm.yaml")
rc1, o1, _ = run("hstudy", ghm, "--H", "1", "--json")
rc2, o2, _ = run("modes", ghm, "--json")
lh = [m["label"] for m in json.loads(o1)["cases"][0]["modes"]] if rc1 == 0 else None
lm = [m["label"] for m in json.loads(o2)["modes"]] if rc2 == 0 else None
check(lh is not None and lh == lm, "hstudy --H 1 labels = modes labels: %s / %s" % (lh, lm))

print("%d passed, %d failed" % (passed, failed))
sys.exit(0 if failed == 0 and passed > 0 else 1)
