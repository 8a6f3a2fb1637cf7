name: plate_restrained
description: >
  The paper's edge-restrained plate (Kong et al. 2023, Sec. 3): 1000 x 1000 x 30 mm, 50 kg.
  Its FEA gives 51.956 Hz and 31.7 kg modal mass (K_plate = 3,378,239 N/m). "Fixed constraints
  on the four edges" is read as restrained edge translations with free edge rotations, i.e.
  soft simple support (w held, both rotations free) of the sandwich with its core's shear:
  52.70 Hz by the shear reference (satsim 52.67 Hz, 32.83 kg); hard SS gives 55.72 Hz
  (Kirchhoff 59.29 Hz / 32.85 kg), clamped 89.2 Hz (Kirchhoff 108.1 Hz / 24.4 kg), so only
  soft SS is consistent with both numbers.
  See docs/plate.md. A unit normal force at the centre; acceleration at the centre.
model:
  kind: plate
  plate:
    size: [1.0, 1.0]
    mass: 50.0
    boundary: simply_supported
    support: soft           # w held, rotations free (the core's shear is the default)
    damping: {ratio: 0.005, reference_hz: 50.0}
analysis:
  method: sine_dwell
  frequencies_hz: [20.0, 52.0, 100.0]
  timestep_s: 7.0e-6
  integrator: RK4
