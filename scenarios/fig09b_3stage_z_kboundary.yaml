name: fig09b_3stage_z_kboundary
description: >
  Kong et al. 2023 Fig. 9b: in-plane Z, lateral boundary stiffness varied, C_boundary = 10, K_iso,z = 152,527 N/m, C_iso = 600 N s/m.
model:
  kind: lumped
  axis: z
  chain:
    - {name: plate, mass: 50.0, stiffness: 600000.0, damping: 10.0}
    - {name: flywheel, mass: 8.0, stiffness: 152527.0, damping: 600.0}
analysis:
  method: sine_dwell
  frequencies_hz: {spacing: log, start_hz: 1.0, stop_hz: 200.0, count: 60}
  timestep_s: 1.0e-4
  integrator: RK4
study:
  parameter: model.chain.0.stiffness
  values: [100000.0, 300000.0, 610108.0, 1000000.0, 3000000.0, 10000000.0]
  label: "K_boundary,z (N/m)"
