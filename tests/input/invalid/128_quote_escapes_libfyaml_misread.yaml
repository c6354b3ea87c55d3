name: 'Bell''''s rotor'
rotor:
  blades: 4
  radius: 5.0
  speed_rpm: 400
blade:
  root:
    type: clamped
    offset: 0.5
  elements: 10
  sections:
    columns: [r, mass, EI_flap, EI_lag, GJ, EA]
    rows:
      - [0.5, 10.0, 1.0e4, 2.0e5, 1.0e4, 1.0e8]
      - [5.0, 10.0, 1.0e4, 2.0e5, 1.0e4, 1.0e8]
