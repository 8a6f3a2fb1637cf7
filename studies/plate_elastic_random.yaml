name: plate_elastic_random
description: >
  Seeded random cases of the plate-isolator with elastic edges (plate_elastic.yaml, linearised
  MuJoCo model, about 4 s a case on this machine): plate-normal and in-plane boundary
  stiffness and damping, the isolator's leg stiffness and the plate's damping ratio. A study
  for a cluster: `satsim study studies/plate_elastic_random.yaml --address tcp://HOST:8786
  --set sampling.samples=2000`.
scenarios:
  plate: ../scenarios/plate_elastic.yaml
set:
  analysis.method: frequency_domain
  analysis.frequencies_hz: {spacing: linear, start_hz: 2.0, stop_hz: 200.0, count: 100}
parameters:
  - {name: k_n, label: "K_b normal (N/m)", path: model.plate.elastic.normal_stiffness,
     range: {start: 1.0e5, stop: 3.0e6, spacing: log}}
  - {name: c_n, label: "C_b normal (N s/m)", path: model.plate.elastic.normal_damping,
     range: {start: 1.0e2, stop: 1.0e5, spacing: log}}
  - {name: k_ip, label: "K_b in-plane (N/m)", path: model.plate.elastic.inplane_stiffness,
     range: {start: 1.0e5, stop: 3.0e6, spacing: log}}
  - {name: c_ip, label: "C_b in-plane (N s/m)", path: model.plate.elastic.inplane_damping,
     range: {start: 1.0e2, stop: 1.0e5, spacing: log}}
  - {name: k_leg, label: "isolator leg stiffness (N/m)", path: model.isolator.leg_stiffness,
     range: {start: 2.0e4, stop: 1.0e5, spacing: log}}
  - {name: zeta_plate, label: "plate damping ratio at 50 Hz", path: model.plate.damping.ratio,
     range: {start: 0.002, stop: 0.02, spacing: log}}
sampling: {kind: random, samples: 16, seed: 0}
outputs:
  - {name: mean_t_x_db, kind: band_mean_db, output: transmissibility_x, band_hz: [20.0, 200.0]}
  - {name: mean_t_y_db, kind: band_mean_db, output: transmissibility_y, band_hz: [20.0, 200.0]}
  - {name: mean_t_z_db, kind: band_mean_db, output: transmissibility_z, band_hz: [20.0, 200.0]}
  - {name: peak_t_y_db, kind: peak_db, output: transmissibility_y}
  - {name: peak_t_y_hz, kind: peak_hz, output: transmissibility_y}
  - {name: first_mode_hz, kind: mode_hz, mode: 1}
