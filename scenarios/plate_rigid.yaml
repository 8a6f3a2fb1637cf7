name: plate_rigid
description: >
  Flywheel on the 6-leg isolator at the centre of the paper's honeycomb plate
  (1 m x 1 m x 30 mm, 50 kg, [0/45/-45/90/core]s) with restrained edges (soft simple support: edge translations held, both rotations free, the reading that fits the paper's 51.956 Hz / 31.7 kg plate mode within 1.4 % / 3.6 % with the core's shear, see docs/plate.md §6) (Kong et al. 2023, Sec. 2/3, Fig. 3).
  Unit forces in X, Y (plate normal) and Z at the wheel's mass centre; force transmissibility
  into the ground.
model:
  kind: isolator
  isolator: {leg_stiffness: 50000.0, leg_damping: 100.0, base_radius: 0.16, platform_radius: 0.10,
             height: 0.08, base_pair_angle_deg: 20.0, platform_pair_angle_deg: 20.0,
             platform_mass: 1.5}
  flywheel: {mass: 8.0, radius: 0.12, thickness: 0.06, mount_angle_deg: 0.0, mount_axis: x}
  plate:
    size: [1.0, 1.0]
    mass: 50.0
    cells: 12
    boundary: simply_supported
    support: soft           # w held, rotations free (the core's shear is the default)
    damping: {ratio: 0.005, reference_hz: 50.0}
analysis:
  method: multisine
  frequencies_hz: {spacing: linear, start_hz: 2.0, stop_hz: 200.0, count: 100}
  multisine: {resolution_hz: 2.0, periods: 2}
  timestep_s: 2.5e-5
  integrator: RK4
