name: boundary_optimize_3stage_xz
description: >
  In-plane (X and Z) elastic boundary of the 3-stage lumped model (Kong et al. 2023, Sec. 4;
  the plate is rigid in-plane, so each direction is a 2-mass chain): one boundary stiffness
  K_b and damping C_b, shared by X and Z as on the plate, that minimise the mean of the X and
  Z force transmissibility over 20-200 Hz, with the boundary carrying plate and wheel as a
  rigid body at 12 Hz or more and no resonance above +10 dB in either direction.
scenarios:
  x: ../scenarios/lumped_3stage_x.yaml
  z: ../scenarios/lumped_3stage_z.yaml
set:
  analysis.method: frequency_domain
  analysis.frequencies_hz: {spacing: linear, start_hz: 1.0, stop_hz: 200.0, count: 200}
parameters:
  - name: k_b
    label: "K_b, in-plane boundary stiffness (N/m)"
    path: model.chain.0.stiffness          # in both scenarios
    range: {start: 3.0e4, stop: 3.0e6, spacing: log, count: 41}
  - name: c_b
    label: "C_b, in-plane boundary damping (N s/m)"
    path: model.chain.0.damping
    range: {start: 1.0e2, stop: 1.0e5, spacing: log, count: 41}
outputs:
  - {name: mean_t_x_db, kind: band_mean_db, scenario: x, output: transmissibility, band_hz: [20.0, 200.0]}
  - {name: mean_t_z_db, kind: band_mean_db, scenario: z, output: transmissibility, band_hz: [20.0, 200.0]}
  - {name: mean_t_db, kind: combine, of: [mean_t_x_db, mean_t_z_db], how: mean}
  - {name: peak_t_x_db, kind: peak_db, scenario: x, output: transmissibility}
  - {name: peak_t_z_db, kind: peak_db, scenario: z, output: transmissibility}
  - {name: peak_t_db, kind: combine, of: [peak_t_x_db, peak_t_z_db], how: max}
  - {name: support_hz, kind: support_hz, scenario: x, stage: plate}
objective: {output: mean_t_db, sense: minimize}
constraints:
  - {output: support_hz, min: 12.0}
  - {output: peak_t_db, max: 10.0}
optimizer: {method: differential_evolution, seed: 0, popsize: 15, maxiter: 100, tol: 1.0e-3}
reference:
  label: "Kong et al. 2023 (hand-picked)"
  values: {k_b: 600000.0, c_b: 2000.0}
verify:
  - name: plate
    scenario: ../scenarios/plate_elastic.yaml
    set:
      analysis.method: frequency_domain
      analysis.frequencies_hz: {spacing: linear, start_hz: 1.0, stop_hz: 200.0, count: 200}
    paths: {k_b: model.plate.elastic.inplane_stiffness, c_b: model.plate.elastic.inplane_damping}
    outputs:
      - {name: plate_mean_t_x_db, kind: band_mean_db, output: transmissibility_x, band_hz: [20.0, 200.0]}
      - {name: plate_mean_t_z_db, kind: band_mean_db, output: transmissibility_z, band_hz: [20.0, 200.0]}
      - {name: plate_peak_t_x_db, kind: peak_db, output: transmissibility_x}
      - {name: plate_peak_t_z_db, kind: peak_db, output: transmissibility_z}
execution: {backend: local}
