name: cube_elastic_dwell
description: >
  Sine-dwell variant of cube_elastic.yaml at 8 cells (the main job's model stepped one line at a
  time; at 12 cells the 200 dwells would take ~3x longer): each dwell starts from the linearised steady state, settles 1 cycle and fits 2 cycles
  with the model's free decays (short dwells, < 0.05 dB on the lumped and plate models).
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
    cells: 8
    bottom_joint: elastic
    damping: {ratio: 0.005, reference_hz: 50.0}
  isolator: {leg_stiffness: 50000.0, leg_damping: 100.0, base_radius: 0.16, platform_radius: 0.10,
             height: 0.08, base_pair_angle_deg: 20.0, platform_pair_angle_deg: 20.0,
             platform_mass: 1.5}
analysis:
  # 1 mN per wheel and axis, as cube_elastic.yaml: the FRF is per newton, and at 1 N the free
  # box's rigid rotations (mrad at 1 Hz) turn the plate sensors' frames enough to mix the
  # multisine's lines (measured there: residual up to -13 dB re the response, 0.5 dB off the
  # linear FRF; at 1 mN below -53 dB). A dwell drives one line at a time; not measured here.
  force_amplitude_n: 1.0e-3
  method: sine_dwell
  frequencies_hz: {spacing: linear, start_hz: 1.0, stop_hz: 200.0, count: 200}
  settle: {initial_state: linear_steady_state, cycles: 1.0, min_time_s: 0.0}
  dwell: {cycles: 2.0, min_time_s: 0.0}
  timestep_s: 2.0e-5
  integrator: Euler
outputs: {plot: true, log: {mcap: false, rerun: false}}
