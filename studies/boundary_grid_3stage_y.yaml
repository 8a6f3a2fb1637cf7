name: boundary_grid_3stage_y
description: >
  Brute-force grid around the optimum of boundary_optimize_3stage_y.yaml (same objective,
  outputs and constraints; 41 x 41 cases over K_b 0.25-0.5 MN/m and C_b 1000-5000 N s/m): heat
  maps of every output, the constraint bounds drawn, the best feasible case and the paper's
  hand-picked values marked.
scenarios:
  y: ../scenarios/lumped_3stage_y.yaml
set:
  analysis.method: frequency_domain
  analysis.frequencies_hz: {spacing: linear, start_hz: 1.0, stop_hz: 200.0, count: 200}
parameters:
  - name: k_b
    label: "K_b, plate-normal boundary stiffness (N/m)"
    path: model.chain.0.stiffness
    range: {start: 2.5e5, stop: 5.0e5, spacing: log, count: 41}
  - name: c_b
    label: "C_b, plate-normal boundary damping (N s/m)"
    path: model.chain.0.damping
    range: {start: 1.0e3, stop: 5.0e3, spacing: log, count: 41}
outputs:
  - {name: mean_t_db, kind: band_mean_db, output: transmissibility, band_hz: [20.0, 200.0]}
  - {name: peak_t_db, kind: peak_db, output: transmissibility}
  - {name: support_hz, kind: support_hz, stage: boundary}
  - {name: boundary_mode_hz, kind: mode_hz, stage: boundary}
objective: {output: mean_t_db, sense: minimize}
constraints:
  - {output: support_hz, min: 12.0}
  - {output: peak_t_db, max: 10.0}
reference:
  label: "Kong et al. 2023 (hand-picked)"
  values: {k_b: 340000.0, c_b: 2000.0}
