name: cube_elastic_speedmap
description: >
  Jitter map: speed map of the cube satellite with the elastically joined bottom plate (the main job's
  cube, cube_elastic.yaml, 12 cells): all six wheels at one speed, 200 speeds from 1000 to
  8000 rpm, each wheel's Honeywell HR12 static and dynamic imbalance (order 1, amplitude
  proportional to the speed squared) driving MuJoCo's model linearised about the spinning
  wheels at that speed (gyroscopic coupling, 1 Hz spin servos). Steady state at every speed
  (no sweep transient; docs/speed_map.md). Per speed and quantity: each order's RSS over
  wheels, the worst case (sum of magnitudes), the RSS, and both over the unknown relative
  phase of static and dynamic imbalance. On the top plate the assumed 20 kg optical payload
  of cube_elastic_payload.yaml on its three mounts: its acceleration, angular rate and
  rotation (line of sight los_payload: rotations about x and z, boresight +y; rad, with
  urad and arcsec in summary.json) beside the plate centres.
model:
  kind: cube
  cube:
    size: 1.145
    plate_mass: 50.0
    cells: 12             # the main job's mesh (cube_elastic.yaml)
    bottom_joint: elastic
    damping: {ratio: 0.005, reference_hz: 50.0}
  isolator: {leg_stiffness: 50000.0, leg_damping: 100.0, base_radius: 0.16, platform_radius: 0.10,
             height: 0.08, base_pair_angle_deg: 20.0, platform_pair_angle_deg: 20.0,
             platform_mass: 1.5}
  payload:                  # the optical payload of cube_elastic_payload.yaml (docs/payload.md)
    mass: 20.0
    size: [0.3, 0.4, 0.3]
    position: [0.5, 0.5]
    height: 0.25
    mounts: {count: 3, radius: 0.15, stiffness: 1.3e6, damping: 80.0}
analysis:
  method: speed_map
  timestep_s: 1.3333333333333333e-05   # as cube_elastic.yaml (a speed map does not step)
  integrator: Euler
  speed_map: {start_rpm: 1000.0, stop_rpm: 8000.0, count: 200, spacing: linear}
  run_up:
    profile: {control: prescribed}
    motor_reaction: inertial
excitation:
  kind: imbalance
  imbalance:
    static: 1.5e-6
    dynamic: 2.2e-7
    seed: 0
outputs: {plot: true, log: {mcap: false, rerun: false}}
