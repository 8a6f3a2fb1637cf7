name: nafems_fv12
description: >
  NAFEMS FV12 (NAFEMS R0015, "Selected benchmarks for natural frequency analysis"): a free
  thin square plate, 10 m x 10 m x 0.05 m, E = 200 GPa, nu = 0.3, rho = 8000 kg/m^3. Reference
  frequencies 1.622, 2.360, 2.922, 4.233, 4.233, 7.416 Hz after the three plate-normal rigid-body
  modes (Kirchhoff, Leissa: 1.622, 2.360, 2.922, 4.190, 4.190, 7.356 Hz). The plate is a
  single isotropic ply of 25 mm on each side of a vanishing core, i.e. a solid 50 mm plate.
  `satsim modes scenarios/nafems_fv12.yaml` lists them; free edges check the twisting term
  that MuJoCo 4.0.1's flex bending gets wrong (docs/flex_bending.md).
model:
  kind: plate
  plate:
    size: [10.0, 10.0]
    mass: 40000.0          # 8000 kg/m^3 x 0.05 m x 100 m^2: no non-structural mass
    boundary: free
    laminate:
      ply: {e1: 2.0e11, e2: 2.0e11, g12: 7.6923e10, g13: 7.6923e10, g23: 7.6923e10,
            nu12: 0.3, density: 8000.0, thickness: 0.025}
      face_layup_deg: [0.0]
      core: {thickness: 1.0e-9, density: 1.0e-6}
    damping: {ratio: 0.0, reference_hz: 1.0}
    # shear: first_order (the default): a solid plate's rotary inertia per mass is 20x the
    # paper sandwich's, so 4x (not the default 32x) keeps its modes within 0.4 % of Leissa
    rotary_inertia_scale: 4.0
analysis:
  method: frequency_domain
  frequencies_hz: {spacing: linear, start_hz: 0.5, stop_hz: 10.0, count: 96}
  timestep_s: 2.9e-5       # Euler limit of this mesh 3.3e-5 s (the light end-corrected corners), 0.9 of it allowed
  integrator: Euler
