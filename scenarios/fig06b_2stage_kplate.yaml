name: fig06b_2stage_kplate
description: >
  Kong et al. 2023 Fig. 6b: 2-stage model, plate stiffness K_plate varied (1, 1/2, 1/5, 1/10 of 3,378,239 N/m), K_iso = 56,321 N/m, C_plate = 10, C_iso = 600 N s/m.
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
  parameter: model.chain.0.stiffness
  values: [3378239.0, 1689119.5, 675647.8, 337823.9]
  label: "K_plate (N/m)"
