name: plate_modes_ss
description: >
  The paper's honeycomb plate (1 m x 1 m x 30 mm, 50 kg, CFRP [0/45/-45/90/core]s on
  aluminium honeycomb) simply supported (hard: w and the edge's tangential rotation held) on its four edges, as a
  MuJoCo flex membrane with satsim's Mindlin triangles (the core's transverse shear) on the
  default near-equilateral mesh (24 cells across). The shear reference: 55.73 Hz fundamental
  (Kirchhoff theory, Navier: 59.29 Hz; SS (1,1) effective mass 64/pi^4 x 50 = 32.85 kg).
  A unit normal force at the centre; plate-normal acceleration at the centre.
model:
  kind: plate
  plate:
    size: [1.0, 1.0]
    mass: 50.0
    boundary: simply_supported
    damping: {ratio: 0.005, reference_hz: 50.0}
analysis:
  method: sine_dwell
  frequencies_hz: [20.0, 59.0, 100.0]
  timestep_s: 7.0e-6
  integrator: RK4
