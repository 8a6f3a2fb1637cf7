name: lumped_1stage
description: >
  Flywheel (8 kg) on the isolator's equivalent single stage (Kong et al. 2023, Sec. 2:
  K_iso = 56,321 N/m gives 13.354 Hz; C_iso = 600 N s/m), on rigid ground.
model:
  kind: lumped
  axis: y
  chain:
    - {name: flywheel, mass: 8.0, stiffness: 56321.0, damping: 600.0}
analysis:
  method: sine_dwell
  frequencies_hz: {spacing: log, start_hz: 1.0, stop_hz: 200.0, count: 60}
  timestep_s: 1.0e-4
  integrator: RK4
