name: fig10a_3stage_x_cboundary
description: >
  Kong et al. 2023 Fig. 10a: in-plane X, lateral boundary damping varied, K_boundary = 600,000 N/m, K_iso,x = 56,321 N/m, C_iso = 600 N s/m.
model:
  kind: lumped
  axis: x
  chain:
    - {name: plate, mass: 50.0, stiffness: 600000.0, damping: 2000.0}
    - {name: flywheel, mass: 8.0, stiffness: 56321.0, damping: 600.0}
analysis:
  method: sine_dwell
  frequencies_hz: {spacing: log, start_hz: 1.0, stop_hz: 200.0, count: 60}
  timestep_s: 1.0e-4
  integrator: RK4
study:
  parameter: model.chain.0.damping
  values: [10.0, 100.0, 1000.0, 2000.0, 10000.0]
  label: "C_boundary,x (N s/m)"
