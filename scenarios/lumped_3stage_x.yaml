name: lumped_3stage_x
description: >
  3-stage model in-plane (x) (Kong et al. 2023, Sec. 4): the plate is rigid in-plane, so the
  plate-centre stage vanishes (M1 = 0) and the whole 50 kg plate rides on the lateral
  boundary, K_b = 600,000 N/m, C_b = 2000 N s/m; flywheel on the isolator, K_iso,x = 56321.0 N/m.
model:
  kind: lumped
  axis: x
  chain:
    - {name: plate, mass: 50.0, stiffness: 600000.0, damping: 2000.0}
    - {name: flywheel, mass: 8.0, stiffness: 56321.0, damping: 600.0}
analysis:
  method: sine_dwell
  frequencies_hz: {spacing: log, start_hz: 1.0, stop_hz: 200.0, count: 80}
  timestep_s: 1.0e-4
  integrator: RK4
