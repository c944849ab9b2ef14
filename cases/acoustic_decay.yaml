name: acoustic_decay
description: >
  Standing acoustic wave in a periodic box (f64): the wave energy decays as exp(-2 Gamma t) with
  Gamma = (lambda + 2 mu) k^2 / (2 rho0), which tells the viscous terms apart: MG lambda = mu, Morris lambda = -mu,
  MG + bulk lambda = kappa - 2 mu / n. Try --set viscosity.model=morris or --set viscosity.bulk.kappa=0.05.
params:
  L: 1.0
  nx: 50
  c0: 10.0
  nu: 0.01
  U: 0.001 * c0   # velocity amplitude: Mach 1e-3, linear acoustics
dim: 2
precision: f64
dx: L / nx
kernel: {type: wendland_c2, h_over_dx: 2.0}
fluid: {rho0: 1.0, c0: c0}
domain: {lo: [0.0, 0.0], hi: [L, 12 * L / nx], periodic: [true, true]}   # 12 rows: 3 supports
geometry:
  fluid:
    - {lo: [0.0, 0.0], hi: [L, 12 * L / nx]}
initial: {type: acoustic_wave, U: U}
viscosity: {model: monaghan_gingold, nu: nu}
probes: {acoustic_decay: true}
time: {end: 2.0}
output:
  diagnostics_every: 5
  frame_interval: 0.2
  color_by: density
  color_range: [1.0 - 0.002, 1.0 + 0.002]
