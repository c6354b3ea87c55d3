name: hinged blade without lag spring or damper
rotor: {blades: 4, radius: 5.0, speed: 40.0}
blade:
  root: {type: hinged, offset: 0.0}
  elements: 4
  sections:
    columns: [r, mass, EI_flap, EI_lag, GJ, EA, I_flap, I_lag, chord]
    rows: [[0.0, 10.0, 1e9, 1e9, 1e8, 1e12, 1e-4, 1e-3, 0.3], [5.0, 10.0, 1e9, 1e9, 1e8, 1e12, 1e-4, 1e-3, 0.3]]
reduction: {modes: 2}
aero:
  stations: 20
  linear: {cl_alpha: 5.7, cl0: 0.0, cd0: 0.01}
  inflow: {model: uniform}
operating: {collective: 10.0}
simulation: {dpsi: 2.0, revs: 30}
