# The GHM of examples/ghm.yaml with its blade's centre of mass 2 mm behind the elastic axis
# (ghm_aft_cg_sections.csv): pitch-flap flutter of the torsion mode above about 360 rpm, the stability test's unstable
# case. Representative data, as the example's.
name: GHM with an aft centre of mass (flutter test)
rotor:
  blades: 4
  radius: 5.2
  speed: 41.36
blade:
  root:
    type: clamped
    offset: 0.4
  pitch: 0.0
  elements: 12
  sections: ghm_aft_cg_sections.csv
structure:
  stiffness_factor: 1.0
  damping:
    model: modal
    ratio: 0.01
reduction:
  modes: 8
aero:
  stations: 20
  airfoils:
    GHM_REP: ../../../examples/ghm_airfoil.c81
  tip_loss: 0.97
  inflow:
    model: peters-haquang
operating:
  density: 1.225
  sound_speed: 340.3
  mu: 0.0
  collective: 8.0
  trim: {ct: 0.0065}
simulation:
  dpsi: 2.0
  revs: 20
