name: cube_elastic
description: >
  Cube satellite (Kong et al. 2023, Sec. 6, Fig. 13/14): six honeycomb plates, 50 kg each,
  edge 1.145 m (1.5 m^3); six flywheel + isolator units on the bottom plate, two with the
  spin axis at 90 deg and four at 45 deg from the plate normal. Bottom plate
  elastically joined to the side plates: 60 vertical (340,000 N/m, 2000 N s/m in total) and 64 transverse (600,000 N/m, 2000 N s/m per direction) spring-dashpots.
  1 N in X, Y and Z at once at every wheel's mass centre; acceleration FRFs at the top and
  side (+x) plate centres.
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
analysis:
  # 1 mN per wheel and axis: the FRF is per newton, and at 1 N the free box's rigid rotations
  # (mrad at 1 Hz) turn the plate sensors' frames enough to mix lines (residual up to -13 dB
  # re the response above 65 Hz, 0.5 dB off the linear FRF); at 1 mN every line is below -50 dB.
  force_amplitude_n: 1.0e-3
  method: multisine
  frequencies_hz: {spacing: linear, start_hz: 1.0, stop_hz: 200.0, count: 200}
  multisine: {resolution_hz: 1.0, periods: 1, runs: 0}  # one period split between the cores (a run each), checked at the joins
  timestep_s: 1.3333333333333333e-05   # 1/75000 s (whole steps per 1 s period); Euler limit 1.35e-5 s with the core's shear
  integrator: Euler
