name: plate_elastic_modes
description: >
  The paper's honeycomb plate (1 m x 1 m x 30 mm, 50 kg) on its elastic boundary (Sec. 5): 60
  plate-normal spring-dashpots along the four edges (340,000 N/m and 2000 N s/m in total) and 64
  in-plane ones (600,000 N/m and 2000 N s/m per direction), edge rotations free. Rigid plate on
  the springs: bounce 13.12 Hz, in-plane 17.43 Hz. A unit normal force at the centre; outputs:
  centre acceleration and force transmissibility into the ground through the normal springs.
model:
  kind: plate
  plate:
    size: [1.0, 1.0]
    mass: 50.0
    boundary: elastic
    damping: {ratio: 0.005, reference_hz: 50.0}
analysis:
  method: sine_dwell
  frequencies_hz: [5.0, 12.4, 40.0]
  timestep_s: 3.3e-6        # RK4 limit of this plate at 24 cells: 3.36e-6 s (0.9 of it; light end-corrected corners)
  integrator: RK4
