# Pitcairn PCA-2 autogiro rotor of the NACA full-scale-tunnel tests (Wheatley & Hood 1935, NACA Report 515), with
# the rotor constants of NACA Report 487 (Wheatley 1934, p. 12-13): 4 blades, R = 22.5 ft = 6.858 m, blades hinged
# "near the axis" (e = 0, TR 487's assumption), chord 15 in (0.381 m) inboard and 22 in (0.559 m) outboard,
# Goettingen 429 section, blade inertia about the flap hinge I1 = 334 slug ft^2 = 452.8 kg m^2.
# The rotor autorotates freely: `aeroblade trim examples/pca2.yaml --autorotation --collective SETTING
# --airspeed V --alpha-disk ALPHA` finds its rotor speed (tests/cli/test_pca2.py compares with TR 515's Tables II-IV;
# results and limits in examples/README.md and docs/theory.md "PCA-2 autogiro").
#
# What the data leave open, and what is assumed here:
# - Pitch. TR 515 gives only a "pitch setting" (0.8, 1.9 or 2.7 deg) and not the station it refers to. TR 487 gives
#   the pitch measured in flight: 2.20 deg inboard of 0.394 R, -0.90 + 5.00 r/R deg outboard (1.07 deg at 0.394 R,
#   4.10 deg at the tip); it includes the blade's torsion under flight loads (about 2.4 deg at the tip). Assumed: the
#   tunnel blades take this loaded distribution, and the pitch setting is the pitch of the blade root (inboard of
#   0.394 R, where the blade is set on the hub): collective = setting, and the `twist` column below is TR 487's
#   distribution minus its root value 2.20 deg (-1.13 deg at 0.394 R, +1.90 deg at the tip). This also makes the
#   2.7 deg setting reach about 4.6 deg at the tip, as TR 515's abstract ("pitch above about 4.5 deg at the blade tip")
#   suggests. Referring the setting to 0.75 R instead lowers the pitch everywhere by 0.65 deg (docs/theory.md).
# - Blade torsion. Rigid in torsion here (stiff GJ, torsion clamped at the root, no chordwise offsets): the elastic
#   twist is in the pitch above, frozen at the flight value, while it really grows with the blade loading.
# - Structure. The blade mass is not printed: a uniform 4.21 kg/m gives TR 487's I1 exactly (m = 3 I1 / R^3, 28.9 kg
#   a blade). The stiffnesses are not known; the values below make the blade stiff (first elastic modes above
#   3/rev), so the rotor flies as TR 487's rigid hinged blades. The lag hinges ("stress-relief hinges", lag motion under
#   1 deg) and the interblade bracing are a lag spring of 5e4 N m/rad (lag at 0.79/rev at 120 rpm) with a damper
#   (about 20 % of critical): a free lag hinge at e = 0 could not hold any torque away from autorotation.
# - Planform. The chord steps out from 15 to 22 in between r = 89 and 124 in (TR 487 fig. 5, read off the drawing,
#   +-3 in): linear in between here. The blade starts about 14 in (0.36 m) from the axis: the sections inboard of it
#   carry a 1 mm chord (no lift or drag to speak of), the format having no cut-out key. TR 487 integrates from r = 0.
# - Airfoil and profile drag. Goettingen 429 is a symmetric section with a nearly fixed centre of pressure (Leishman,
#   "Airfoils for Autogiros", heli-air.net 2016); no table of it is at hand. pca2_g429.c81 is made for this model from
#   TR 487's constants for this rotor: CL = 5.85 per rad x alpha and CD = 0.012 (TR 487's mean profile-drag
#   coefficient, 1.5 x the section minimum 0.008) for |alpha| <= 12 deg, CM = 0; beyond 14 deg (stall, reversed flow)
#   the NACA 0012 table naca0012.c81 (MBDyn data) at Mach 0.3; the same at every Mach number (tip Mach number at most
#   0.46). Symmetric, so the pitch is measured from the zero-lift line, as in TR 487. With the NACA 0012 table itself
#   (lift slope 6.0 per rad, drag 0.008 rising to 0.011 at 6 deg) the rotor turns faster: mu 8-13 % below TR 515's on
#   average over 0.15 <= mu <= 0.45, against 1-5 % with this table. Reynolds-number effects (TR 515's rotor turns relatively slower at 98 rpm than at 148 rpm, at
#   the same disk angle) and the faired protuberances' drag are not modelled.
# - Discretisation: 30 aero stations (centres of equal strips) cross the cut-out, the pitch step at 0.394 R and the
#   tip-loss edge at B R as steps, so the rotor speed moves by up to 0.7 % between 20 and 80 stations (no trend);
#   4 modes (1L, 1F, 2F, 2L): 2 modes move it by 1-3 %, 6 by 0.05 %.
# - Tip loss: B = 0.959 (TR 487: half the tip chord carries no lift). Inflow: uniform momentum (Glauert), as TR 487.
# - Density: not given by TR 515; ISA sea level 1.225 kg/m^3 (the tunnel is at Langley Field, near sea level).
# - Hub drag: not modelled (no hub, fairing or mounting); TR 515's CD presumably includes some of it, and the
#   tunnel's jet-boundary and tare corrections are unknown.
name: Pitcairn PCA-2 autogiro rotor (NACA TR 515 / TR 487)
rotor:
  blades: 4
  radius: 6.858
  speed_rpm: 120.0
blade:
  root:
    type: hinged
    offset: 0.0
    flap_spring: 0.0
    lag_spring: 5.0e4
    lag_damper: 2000.0
  pitch: 0.0
  elements: 12
  sections:
    columns: [r, mass, EI_flap, EI_lag, GJ, EA, I_flap, I_lag, twist, chord, airfoil]
    rows:
      - [0.0,    4.2115, 1.0e5, 1.0e6, 1.0e5, 1.0e8, 0.002, 0.08,  0.0,   0.001,  G429]
      - [0.3556, 4.2115, 1.0e5, 1.0e6, 1.0e5, 1.0e8, 0.002, 0.08,  0.0,   0.001,  G429]
      - [0.3560, 4.2115, 1.0e5, 1.0e6, 1.0e5, 1.0e8, 0.002, 0.08,  0.0,   0.381,  G429]
      - [2.2606, 4.2115, 1.0e5, 1.0e6, 1.0e5, 1.0e8, 0.002, 0.08,  0.0,   0.381,  G429]
      - [2.6986, 4.2115, 1.0e5, 1.0e6, 1.0e5, 1.0e8, 0.002, 0.08,  0.0,   0.4687, G429]
      - [2.7021, 4.2115, 1.0e5, 1.0e6, 1.0e5, 1.0e8, 0.002, 0.08, -1.131, 0.4694, G429]
      - [3.1496, 4.2115, 1.0e5, 1.0e6, 1.0e5, 1.0e8, 0.002, 0.08, -0.805, 0.559,  G429]
      - [6.858,  4.2115, 1.0e5, 1.0e6, 1.0e5, 1.0e8, 0.002, 0.08,  1.896, 0.559,  G429]
reduction:
  modes: 4
aero:
  stations: 30
  airfoils:
    G429: pca2_g429.c81
  tip_loss: 0.959
  inflow:
    model: uniform
operating:
  density: 1.225
  sound_speed: 340.3
  collective: 1.9
simulation:
  dpsi: 3.0 # 120 steps a revolution (a multiple of 4: quarter-revolution shooting); 2 deg: the same rotor speeds to 1e-5
