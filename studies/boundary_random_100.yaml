name: boundary_random_100
description: >
  100 seeded random cases of the 3-stage lumped model (Y): plate-normal boundary stiffness
  and damping (log-uniform), plate damping and the isolator's equivalent stiffness. Small
  enough for a laptop (about 2 s on 2 cores), large enough to try a Dask cluster:
  `satsim study studies/boundary_random_100.yaml --address tcp://scheduler:8786`
  (or raise sampling.samples with --set sampling.samples=100000).
scenarios:
  y: ../scenarios/lumped_3stage_y.yaml
set:
  analysis.method: frequency_domain
  analysis.frequencies_hz: {spacing: linear, start_hz: 1.0, stop_hz: 200.0, count: 200}
parameters:
  - {name: k_b, label: "K_b (N/m)", path: model.chain.0.stiffness,
     range: {start: 1.0e5, stop: 3.0e6, spacing: log}}
  - {name: c_b, label: "C_b (N s/m)", path: model.chain.0.damping,
     range: {start: 1.0e2, stop: 1.0e5, spacing: log}}
  - {name: c_plate, label: "C_plate (N s/m)", path: model.chain.1.damping,
     range: {start: 1.0, stop: 1000.0, spacing: log}}
  - {name: k_iso, label: "K_iso (N/m)", path: model.chain.2.stiffness,
     range: {start: 2.0e4, stop: 2.0e5, spacing: log}}
sampling: {kind: random, samples: 100, seed: 0}
outputs:
  - {name: mean_t_db, kind: band_mean_db, output: transmissibility, band_hz: [20.0, 200.0]}
  - {name: mean_accel_flywheel, kind: band_mean, output: accel_flywheel, band_hz: [1.0, 100.0]}
  - {name: peak_t_db, kind: peak_db, output: transmissibility}
  - {name: peak_t_hz, kind: peak_hz, output: transmissibility}
  - {name: first_mode_hz, kind: mode_hz, mode: 1}
  - {name: support_hz, kind: support_hz, stage: boundary}
objective: {output: mean_t_db, sense: minimize}
constraints:
  - {output: support_hz, min: 12.0}
  - {output: peak_t_db, max: 10.0}
execution: {backend: local, address: null, workers: null}
