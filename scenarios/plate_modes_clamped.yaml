name: plate_modes_clamped
description: >
  The paper's honeycomb plate (1 m x 1 m x 30 mm, 50 kg) clamped on its four edges (edge
  vertices pinned, edge slopes held at zero by the bending model), on the default mesh (24
  cells across).
  With the core's shear (the default) the reference gives 89.2 Hz (Kirchhoff theory, Leissa
  35.99: 108.1 Hz fundamental, 24.4 kg effective mass). A unit normal force at the centre; acceleration at the centre.
model:
  kind: plate
  plate:
    size: [1.0, 1.0]
    mass: 50.0
    boundary: clamped
    damping: {ratio: 0.005, reference_hz: 50.0}
analysis:
  method: sine_dwell
  frequencies_hz: [40.0, 108.0, 160.0]
  timestep_s: 8.0e-6
  integrator: RK4
