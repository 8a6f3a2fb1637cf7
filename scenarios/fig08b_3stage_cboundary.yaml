name: fig08b_3stage_cboundary
description: >
  Kong et al. 2023 Fig. 8b: 3-stage model (Y), boundary damping C_boundary varied, K_boundary = 0.1 K_plate, C_plate = 10, C_iso = 600 N s/m.
model:
  kind: lumped
  axis: y
  chain:
    - {name: boundary, mass: 18.3, stiffness: 337800.0, damping: 100.0}
    - {name: plate, mass: 31.7, stiffness: 3378239.0, damping: 10.0}
    - {name: flywheel, mass: 8.0, stiffness: 56321.0, damping: 600.0}
analysis:
  method: sine_dwell
  frequencies_hz: {spacing: log, start_hz: 1.0, stop_hz: 200.0, count: 60}
  timestep_s: 1.0e-4
  integrator: RK4
study:
  parameter: model.chain.0.damping
  values: [100.0, 1000.0, 2000.0, 10000.0, 100000.0]
  label: "C_boundary (N s/m)"
