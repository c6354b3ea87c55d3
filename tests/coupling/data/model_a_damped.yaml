# Model A: a rigid, centrally hinged blade on a lag spring (4 blades, R 5 m, Omega 40 rad/s), linear lift 5.73/rad,
# no drag, uniform inflow, no tip loss. Kept modes: 1F at 1.0/rev, 1L at 4.3/rev, then the elastic modes at ~545 and
# ~1760/rev (the stiff "rigid" beam), which an explicit integrator cannot step at 2 deg.
name: model A (2 % modal damping) rigid hinged blade on a lag spring
rotor: {blades: 4, radius: 5.0, speed: 40.0}
blade:
  root: {type: hinged, offset: 0.0, lag_spring: 1.0e7}
  elements: 10
  sections:
    columns: [r, mass, EI_flap, EI_lag, GJ, EA, I_flap, I_lag, chord]
    rows: [[0, 8, 1e10, 1e10, 1e10, 1e12, 0.001, 0.02, 0.3], [5, 8, 1e10, 1e10, 1e10, 1e12, 0.001, 0.02, 0.3]]
reduction: {modes: 2}
structure: {damping: {model: modal, ratio: 0.02}}
aero:
  stations: 40
  linear: {cl_alpha: 5.73, cl0: 0.0, cd0: 0.0, cd1: 0.0, cd2: 0.0, cm0: 0.0}
  inflow: {model: uniform}
operating: {density: 1.225, collective: 7.0}
simulation: {dpsi: 2.0}
