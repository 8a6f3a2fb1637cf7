name: fig06a_2stage_kiso
description: >
  Kong et al. 2023 Fig. 6a: 2-stage model, isolator stiffness K_iso varied (1, 1/2, 1/4, 1/10 of 56,321 N/m), K_plate = 3,378,239 N/m, C_plate = 10, C_iso = 600 N s/m.
model:
  kind: lumped
  axis: y
  chain:
    - {name: plate, mass: 31.7, stiffness: 3378239.0, damping: 10.0}
    - {name: flywheel, mass: 8.0, stiffness: 56321.0, damping: 600.0}
analysis:
  method: sine_dwell
  frequencies_hz: {spacing: log, start_hz: 1.0, stop_hz: 200.0, count: 60}
  timestep_s: 1.0e-4
  integrator: RK4
study:
  parameter: model.chain.1.stiffness
  values: [56321.0, 28160.5, 14080.25, 5632.1]
  label: "K_iso (N/m)"
