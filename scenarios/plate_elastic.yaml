name: plate_elastic
description: >
  Flywheel on the 6-leg isolator at the centre of the paper's honeycomb plate
  (1 m x 1 m x 30 mm, 50 kg, [0/45/-45/90/core]s) with elastic edges: 60 vertical spring-dashpots (340,000 N/m, 2000 N s/m in total) and 64 in-plane ones (600,000 N/m, 2000 N s/m per direction) (Sec. 5, Fig. 12).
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
    boundary: elastic
    damping: {ratio: 0.005, reference_hz: 50.0}
analysis:
  method: multisine
  frequencies_hz: {spacing: linear, start_hz: 2.0, stop_hz: 200.0, count: 100}
  multisine: {resolution_hz: 2.0, periods: 2}
  timestep_s: 1.5e-5
  integrator: RK4
