name: lumped_3stage_y
description: >
  3-stage model with the elastic boundary, plate normal Y (Kong et al. 2023, Sec. 4):
  boundary mass 18.3 kg on K_b = 337,800 N/m, C_b = 2000 N s/m; plate centre 31.7 kg on
  K_plate; flywheel on the isolator.
model:
  kind: lumped
  axis: y
  chain:
    - {name: boundary, mass: 18.3, stiffness: 337800.0, damping: 2000.0}
    - {name: plate, mass: 31.7, stiffness: 3378239.0, damping: 10.0}
    - {name: flywheel, mass: 8.0, stiffness: 56321.0, damping: 600.0}
analysis:
  method: sine_dwell
  frequencies_hz: {spacing: log, start_hz: 1.0, stop_hz: 200.0, count: 80}
  timestep_s: 1.0e-4
  integrator: RK4
