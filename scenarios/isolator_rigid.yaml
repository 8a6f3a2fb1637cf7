name: isolator_rigid
description: >
  Flywheel (8 kg solid cylinder, r = 0.12 m, 0.06 m thick) on a 6-leg isolator on rigid
  ground (Kong et al. 2023, Sec. 2, Fig. 3): legs K = 50,000 N/m, C = 100 N s/m, platform
  1.5 kg. Geometry (base radius 0.16 m, platform radius 0.10 m, height 0.08 m, pairs 20 deg
  apart) chosen so the coupled lateral-rocking fundamental is ~14 Hz, the paper's value.
  Unit forces in X, Y (normal) and Z at the wheel's mass centre.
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
  method: sine_dwell
  frequencies_hz: {spacing: log, start_hz: 1.0, stop_hz: 200.0, count: 60}
  timestep_s: 1.0e-4
  integrator: RK4
