name: boundary_damping_3stage_y
description: >
  One-parameter study (overlay): plate-normal boundary damping C_b of the 3-stage lumped
  model at the paper's K_b = 337,800 N/m (Kong et al. 2023, Fig. 8b: 1e5 N s/m behaves like a
  rigid boundary, 100 leaves two high peaks, 1000-10000 improves). Time domain (periodic
  multisine, 1 Hz lines) beside the linearised FRF.
scenarios:
  y: ../scenarios/lumped_3stage_y.yaml
set:
  analysis.method: multisine
  analysis.frequencies_hz: {spacing: linear, start_hz: 1.0, stop_hz: 200.0, count: 200}
  analysis.threads: 1              # one MuJoCo thread per case: the workers share the cores
parameters:
  - name: c_b
    label: "C_b (N s/m)"
    path: model.chain.0.damping
    values: [100.0, 1000.0, 2000.0, 10000.0, 100000.0]
outputs:
  - {name: mean_t_db, kind: band_mean_db, output: transmissibility, band_hz: [20.0, 200.0]}
  - {name: mean_accel_flywheel, kind: band_mean, output: accel_flywheel, band_hz: [1.0, 100.0]}
  - {name: peak_t_db, kind: peak_db, output: transmissibility}
  - {name: peak_t_hz, kind: peak_hz, output: transmissibility}
  - {name: plate_peak_t_db, kind: peak_db, output: transmissibility, band_hz: [40.0, 200.0]}
  - {name: plate_peak_t_hz, kind: peak_hz, output: transmissibility, band_hz: [40.0, 200.0]}
