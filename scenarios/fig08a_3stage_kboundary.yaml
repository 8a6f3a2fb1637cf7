name: fig08a_3stage_kboundary
description: >
  Kong et al. 2023 Fig. 8a: 3-stage model (Y), boundary stiffness K_boundary varied (0.05 to 1 K_plate), C_plate = 10, C_iso = 600, C_boundary = 100 N s/m.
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
  parameter: model.chain.0.stiffness
  values: [168912.0, 337824.0, 675648.0, 1689120.0, 3378239.0]
  label: "K_boundary (N/m)"
