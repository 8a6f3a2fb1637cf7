name: isolator_runup
description: >
  Run-up of the 8 kg flywheel on the 6-leg isolator on rigid ground (isolator_rigid.yaml),
  1000 -> 8000 rpm in 30 s at constant acceleration, speed prescribed (feedforward torque
  plus a 1 Hz PD servo on the hinge). Static and dynamic imbalance of the Honeywell HR12
  (U_s = 1.5e-6 kg m, U_d = 2.2e-7 kg m^2) applied at the wheel's mass centre; order 1
  tracked against wheel speed; the spinning rotor's gyroscopic coupling splits the rocking
  modes into forward and backward whirl (Campbell plot). Order 1 sweeps at 3.9 Hz/s: its
  least damped crossing (17.0 Hz, zeta 0.11, at ~1020 rpm) spends ~11 decay time constants in
  the half-power band (quasi-steady criterion >= 10; see docs/runup.md).
model:
  kind: isolator
  isolator:
    leg_stiffness: 50000.0
    leg_damping: 100.0
    base_radius: 0.16
    platform_radius: 0.10
    height: 0.08
    base_pair_angle_deg: 20.0
    platform_pair_angle_deg: 20.0
    platform_mass: 1.5
  flywheel: {mass: 8.0, radius: 0.12, thickness: 0.06, mount_angle_deg: 0.0, mount_axis: x}
analysis:
  method: run_up
  timestep_s: 1.0e-4
  integrator: RK4
  settle: {initial_state: linear_steady_state, cycles: 4, min_time_s: 0.5}
  run_up:
    profile: {kind: linear, start_rpm: 1000.0, stop_rpm: 8000.0, duration_s: 30.0,
              control: prescribed}
    orders: [1.0]
excitation:
  kind: imbalance
  imbalance:
    static: 1.5e-6
    dynamic: 2.2e-7
    method: applied
    seed: 0
outputs: {plot: true, log: {mcap: true, rerun: true}}   # log.mcap, recording.rrd: docs/logging.md "Run-ups"
