name: cube_elastic_payload
description: >
  cube_elastic (Kong et al. 2023, Sec. 6: six 50 kg honeycomb plates, edge 1.145 m, elastic
  bottom joint, six flywheel + isolator units) with an optical payload on the top plate, in
  the frequency domain (seconds). The payload is an assumed instrument, not from the paper:
  20 kg, a uniform 0.3 x 0.4 x 0.3 m box (x, y, z; 0.4 m tall), centred on the plate, mass
  centre 0.25 m above the plate's mid-surface (a 0.05 m mount stand under the box), on three
  mounts at 0.15 m radius, 1.3e6 N/m and 80 N s/m per mount and direction. On a rigid ground
  these give mount modes of 24.6 (2, rocking with sway: the mass centre sits high over a small
  mount circle), 70.3 (bounce), 86.1 (torsion about y) and 147.7 Hz (2, sway with rocking), so
  four of six in the 50-150 Hz band of optical-bench mounts; the dashpots' damping ratio
  grows with frequency (zeta = c w / 2k: 0.5 % at 25 Hz, 1.4 % at 70 Hz, 2.9 % at 148 Hz). Outputs: the plate centres as cube_elastic, plus the
  payload's acceleration, angular rate and rotation at its mass centre (docs/payload.md).
model:
  kind: cube
  cube:
    size: 1.145
    plate_mass: 50.0
    cells: 12             # default mesh; with the core's shear, bare-box modes vs the shell FE: rigid within 1.0 %, elastic within 1.6 %; mean accelerations within 0.5 % (docs/cube.md)
    bottom_joint: elastic
    damping: {ratio: 0.005, reference_hz: 50.0}
  isolator: {leg_stiffness: 50000.0, leg_damping: 100.0, base_radius: 0.16, platform_radius: 0.10,
             height: 0.08, base_pair_angle_deg: 20.0, platform_pair_angle_deg: 20.0,
             platform_mass: 1.5}
  payload:
    mass: 20.0
    size: [0.3, 0.4, 0.3]   # m along x, y, z: Ixx = Izz = 0.4167, Iyy = 0.3 kg m^2
    position: [0.5, 0.5]
    height: 0.25
    mounts: {count: 3, radius: 0.15, stiffness: 1.3e6, damping: 80.0}
analysis:
  force_amplitude_n: 1.0e-3
  method: frequency_domain
  frequencies_hz: {spacing: linear, start_hz: 1.0, stop_hz: 200.0, count: 200}
  timestep_s: 1.3333333333333333e-05   # used by time-domain variants only (Euler limit: satsim validate)
  integrator: Euler
