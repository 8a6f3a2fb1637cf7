name: fig10b_3stage_z_cboundary
description: >
  Kong et al. 2023 Fig. 10b: in-plane Z, lateral boundary damping varied, K_boundary = 600,000 N/m, K_iso,z = 152,527 N/m, C_iso = 600 N s/m.
model:
  kind: lumped
  axis: z
  chain:
    - {name: plate, mass: 50.0, stiffness: 600000.0, damping: 2000.0}
    - {name: flywheel, mass: 8.0, stiffness: 152527.0, damping: 600.0}
analysis:
  method: sine_dwell
  frequencies_hz: {spacing: log, start_hz: 1.0, stop_hz: 200.0, count: 60}
  timestep_s: 1.0e-4
  integrator: RK4
study:
  parameter: model.chain.0.damping
  values: [10.0, 100.0, 1000.0, 2000.0, 10000.0]
  label: "C_boundary,z (N s/m)"
