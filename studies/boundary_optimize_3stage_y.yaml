name: boundary_optimize_3stage_y
description: >
  Plate-normal (Y) elastic boundary of the 3-stage lumped model (Kong et al. 2023, Sec. 4):
  the boundary stiffness K_b and damping C_b that minimise the mean force transmissibility
  over 20-200 Hz, with the boundary still carrying the plate and wheel as a rigid body at
  12 Hz or more (static stiffness: 1.7 mm deflection per g) and no resonance above +10 dB.
scenarios:
  y: ../scenarios/lumped_3stage_y.yaml
set:                             # applied to the scenario before every case
  analysis.method: frequency_domain
  analysis.frequencies_hz: {spacing: linear, start_hz: 1.0, stop_hz: 200.0, count: 200}
parameters:
  - name: k_b
    label: "K_b, plate-normal boundary stiffness (N/m)"
    path: model.chain.0.stiffness
    range: {start: 3.0e4, stop: 3.0e6, spacing: log, count: 41}
  - name: c_b
    label: "C_b, plate-normal boundary damping (N s/m)"
    path: model.chain.0.damping
    range: {start: 1.0e2, stop: 1.0e5, spacing: log, count: 41}
outputs:
  - {name: mean_t_db, kind: band_mean_db, output: transmissibility, band_hz: [20.0, 200.0]}
  - {name: peak_t_db, kind: peak_db, output: transmissibility}
  - {name: peak_t_hz, kind: peak_hz, output: transmissibility}
  - {name: support_hz, kind: support_hz, stage: boundary}
  - {name: boundary_mode_hz, kind: mode_hz, stage: boundary}
  - {name: first_mode_hz, kind: mode_hz, mode: 1}
objective: {output: mean_t_db, sense: minimize}
constraints:
  - {output: support_hz, min: 12.0}
  - {output: peak_t_db, max: 10.0}
optimizer: {method: differential_evolution, seed: 0, popsize: 15, maxiter: 100, tol: 1.0e-3}
reference:
  label: "Kong et al. 2023 (hand-picked)"
  values: {k_b: 340000.0, c_b: 2000.0}
verify:
  - name: plate
    scenario: ../scenarios/plate_elastic.yaml
    set:
      analysis.method: frequency_domain
      analysis.frequencies_hz: {spacing: linear, start_hz: 1.0, stop_hz: 200.0, count: 200}
    paths: {k_b: model.plate.elastic.normal_stiffness, c_b: model.plate.elastic.normal_damping}
    outputs:
      - {name: plate_mean_t_y_db, kind: band_mean_db, output: transmissibility_y, band_hz: [20.0, 200.0]}
      - {name: plate_mean_t_y_30_200_db, kind: band_mean_db, output: transmissibility_y, band_hz: [30.0, 200.0]}
      - {name: plate_peak_t_y_db, kind: peak_db, output: transmissibility_y}
      - {name: plate_peak_t_y_hz, kind: peak_hz, output: transmissibility_y}
execution: {backend: local}
