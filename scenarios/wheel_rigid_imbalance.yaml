name: wheel_rigid_imbalance
description: >
  The 8 kg flywheel (solid cylinder, r = 0.12 m, 0.06 m thick) on a rigid mount, at three
  constant speeds (1000, 4500 and 8000 rpm: a stepped profile, raised-cosine speed changes
  between plateaus). The rotor itself carries the Honeywell HR12 imbalance (centre of mass
  offset U_s / m, product of inertia U_d), so MuJoCo produces the loads; a 6-axis load cell
  at the wheel's mass centre reads the force U_s Omega^2 and torque U_d Omega^2 transmitted
  into the mount (order 1). The isolator section only places the wheel; its legs carry no
  load on a rigid mount.
model:
  kind: isolator
  mount: rigid
  flywheel: {mass: 8.0, radius: 0.12, thickness: 0.06, mount_angle_deg: 0.0, mount_axis: x}
analysis:
  method: run_up
  timestep_s: 1.0e-4
  integrator: RK4
  settle: {initial_state: rest, cycles: 0.0, min_time_s: 0.05}
  run_up:
    profile: {kind: stepped, start_rpm: 1000.0, stop_rpm: 8000.0, duration_s: 1.5, steps: 3,
              control: prescribed}
    orders: [1.0]
excitation:
  kind: imbalance
  imbalance: {static: 1.5e-6, dynamic: 2.2e-7, method: physical, seed: 0}
outputs: {plot: true, log: {mcap: false, rerun: false}}
