name: cube_rigid_runup
description: >
  Run-up of all six flywheels of the cube satellite with the rigidly joined bottom plate
  (cube_rigid.yaml, but 8 cells: within 2.0 % of the FE reference on the mean accelerations,
  2.2 % (rigid) / 2.6 % (elastic bottom) on the bare box modes; Euler 2e-5 s). Every wheel follows the same speed
  schedule, 1000 -> 8000 rpm at constant acceleration, prescribed (feedforward torque plus a
  1 Hz PD servo on each hinge), the motors reacting on inertial space (an ideal attitude
  control absorbs the spin-up momentum of the free-floating cube). Honeywell HR12 static and
  dynamic imbalance (U_s = 1.5e-6 kg m, U_d = 2.2e-7 kg m^2) applied at each wheel's mass
  centre; each wheel's imbalance starts at its own angle (wheel 0 at 0, the others drawn
  from seed 0). Order 1 of the absolute acceleration (m/s^2) at the top and side (+x) plate
  centres tracked against wheel speed, beside the linearised spinning model's prediction.
  The sweep is far too fast to be quasi-steady for the lightly damped plate modes (see
  docs/runup.md): near their crossings the tracks show the transient sweep response.
model:
  kind: cube
  cube:
    size: 1.145
    plate_mass: 50.0
    cells: 8
    bottom_joint: rigid
    damping: {ratio: 0.005, reference_hz: 50.0}
  isolator: {leg_stiffness: 50000.0, leg_damping: 100.0, base_radius: 0.16, platform_radius: 0.10,
             height: 0.08, base_pair_angle_deg: 20.0, platform_pair_angle_deg: 20.0,
             platform_mass: 1.5}
analysis:
  method: run_up
  timestep_s: 2.0e-5
  integrator: Euler
  settle: {initial_state: linear_steady_state, cycles: 2, min_time_s: 0.05}
  run_up:
    profile: {kind: linear, start_rpm: 1000.0, stop_rpm: 8000.0, duration_s: 6.0,
              control: prescribed}
    orders: [1.0]
    motor_reaction: inertial
excitation:
  kind: imbalance
  imbalance:
    static: 1.5e-6
    dynamic: 2.2e-7
    method: applied
    seed: 0
outputs: {plot: true, log: {mcap: true, rerun: true}}   # log.mcap, recording.rrd: docs/logging.md "Run-ups"
