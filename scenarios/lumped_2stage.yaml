name: lumped_2stage
description: >
  2-stage plate-isolator model (Kong et al. 2023, Sec. 3, Fig. 4): plate fundamental modal
  mass 31.7 kg on K_plate = 3,378,239 N/m (51.956 Hz), flywheel 8 kg on the isolator.
model:
  kind: lumped
  axis: y
  chain:
    - {name: plate, mass: 31.7, stiffness: 3378239.0, damping: 10.0}
    - {name: flywheel, mass: 8.0, stiffness: 56321.0, damping: 600.0}
analysis:
  method: sine_dwell
  frequencies_hz: {spacing: log, start_hz: 1.0, stop_hz: 200.0, count: 80}
  timestep_s: 1.0e-4
  integrator: RK4
