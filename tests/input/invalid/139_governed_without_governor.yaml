rotor:
  blades: 2
  radius: 5.0
  speed_rpm: 400
  inertia: 100.0
  speed_dof: governed
blade:
  root:
    type: clamped
    offset: 0.3
  elements: 4
  sections:
    columns: [r, mass, EI_flap, EI_lag, GJ, EA]
    rows:
      - [0.3, 10.0, 1.0e6, 1.0e7, 1.0e6, 1.0e9]
      - [5.0, 10.0, 1.0e6, 1.0e7, 1.0e6, 1.0e9]
