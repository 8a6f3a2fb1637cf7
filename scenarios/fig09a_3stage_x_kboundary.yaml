name: fig09a_3stage_x_kboundary
description: >
  Kong et al. 2023 Fig. 9a: in-plane X (plate rigid in-plane: 50 kg on the lateral boundary), lateral boundary stiffness varied, C_boundary = 10, K_iso,x = 56,321 N/m, C_iso = 600 N s/m.
model:
  kind: lumped
  axis: x
  chain:
    - {name: plate, mass: 50.0, stiffness: 600000.0, damping: 10.0}
    - {name: flywheel, mass: 8.0, stiffness: 56321.0, damping: 600.0}
analysis:
  method: sine_dwell
  frequencies_hz: {spacing: log, start_hz: 1.0, stop_hz: 200.0, count: 60}
  timestep_s: 1.0e-4
  integrator: RK4
study:
  parameter: model.chain.0.stiffness
  values: [100000.0, 300000.0, 563210.0, 1000000.0, 3000000.0, 10000000.0]
  label: "K_boundary,x (N/m)"
